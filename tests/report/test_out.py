"""The report replaces only what it wrote itself; a report older than its run is stale."""

from __future__ import annotations

import json

import pytest

from campaign.report import ReportError, render_report


def test_a_report_replaces_its_own_and_says_when_it_was_stale(tiny_run):
    first = render_report(tiny_run)
    assert first.pdf == tiny_run / "report.pdf" and first.warnings == []
    manifest = json.loads((tiny_run / "manifest.json").read_text())
    (entry,) = manifest["reports"]
    assert entry["pdf"] == "report.pdf" and entry["stale"] is False
    assert set(entry["made_from"]) == {"results.json", "validation.json", "plan.yaml",
                                       "discussion.md"}
    disc = tiny_run / "discussion.md"
    disc.write_text(disc.read_text() + "\nThe engineer's remark.\n")
    plan = tiny_run / "plan.yaml"
    plan.write_text(plan.read_text() + "\n# edited after the run\n")
    second = render_report(tiny_run)  # its own, unchanged file: replaced
    assert len(second.warnings) == 2
    assert second.warnings[0] == (f"{plan}: edited after the run (the plan as run: its "
                                  "SHA-256 differs from the manifest's)")
    assert second.warnings[1].startswith("report.pdf (made ")
    assert second.warnings[1].endswith("is stale: plan.yaml, discussion.md changed since")
    from pypdf import PdfReader

    text = " ".join(" ".join((p.extract_text() or "").split())
                    for p in PdfReader(second.pdf).pages[:6])  # after the lists
    assert "Files of the run folder were changed after the run" in text
    assert "plan.yaml: edited after the run" in text
    manifest = json.loads((tiny_run / "manifest.json").read_text())
    assert len(manifest["reports"]) == 1 and manifest["reports"][0]["created"] >= entry["created"]


def test_an_existing_file_that_is_not_its_report_is_never_replaced(tiny_run, tmp_path):
    victim = tmp_path / "victim"
    victim.mkdir()
    plan = victim / "example.yaml"
    plan.write_text("the user's plan")
    with pytest.raises(ReportError, match=r"example.yaml: expected a file name ending in .pdf"):
        render_report(tiny_run, out_pdf=plan)
    important = victim / "important.pdf"
    important.write_bytes(b"%PDF-1.4 someone else's")
    with pytest.raises(ReportError, match=r"important.pdf: exists and is not a report this run "
                                          r"made .*choose another --out, or --force"):
        render_report(tiny_run, out_pdf=important)
    important.unlink()
    (victim / "important.html").write_text("<p>the user's page</p>")
    with pytest.raises(ReportError, match=r"important.html: exists and is not a report"):
        render_report(tiny_run, out_pdf=important, keep_html=True)
    (victim / "important.html").unlink()
    files = victim / "important_files"
    files.mkdir()
    (files / "notes.txt").write_text("the user's notes")
    with pytest.raises(ReportError, match=r"important_files: exists and is not a figure folder"):
        render_report(tiny_run, out_pdf=important, keep_html=True)
    assert (files / "notes.txt").read_text() == "the user's notes"
    assert plan.read_text() == "the user's plan" and not important.exists()
    # the tool's own report beside the user's file is fine; --force replaces anything
    (victim / "important.html").write_text("<p>the user's page</p>")
    out = render_report(tiny_run, out_pdf=important, keep_html=True, force=True)
    assert out.pdf.read_bytes().startswith(b"%PDF")
    assert "the user's page" not in out.html.read_text()
    assert (files / ".campaign-figures").is_file() and not (files / "notes.txt").exists()


def test_a_re_render_replaces_the_figures_whole_and_a_failed_one_leaves_them(tiny_run,
                                                                             monkeypatch):
    from campaign.report import render as R

    first = render_report(tiny_run)
    folder = tiny_run / "figures"
    assert first.figures_folder == folder
    names = sorted(p.name for p in folder.iterdir())
    assert len([n for n in names if n.endswith(".svg")]) == first.figures
    (folder / "figure-99-left-over.svg").write_text("<svg/>")  # as if an older report's
    second = render_report(tiny_run)
    assert sorted(p.name for p in folder.iterdir()) == names  # replaced whole
    stamp = {p.name: p.stat().st_mtime_ns for p in folder.iterdir()}

    def fail(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(R, "write_pdf", fail)
    with pytest.raises(OSError, match="disk full"):
        render_report(tiny_run)
    assert {p.name: p.stat().st_mtime_ns for p in folder.iterdir()} == stamp
    assert not [p for p in tiny_run.iterdir() if p.name.startswith(".figures")]
    assert second.figures == first.figures


def test_a_figures_folder_that_is_not_the_tools_is_never_replaced(tiny_run):
    folder = tiny_run / "figures"
    folder.mkdir()
    (folder / "photo.jpg").write_bytes(b"the engineer's photo")
    with pytest.raises(ReportError, match=r"figures: exists and is not a figure folder this "
                                          r"tool made"):
        render_report(tiny_run)
    assert (folder / "photo.jpg").read_bytes() == b"the engineer's photo"
    other = render_report(tiny_run, out_pdf=tiny_run / "draft.pdf")
    assert other.figures_folder == tiny_run / "draft-figures"
    assert len(list(other.figures_folder.glob("*.png"))) == other.figures
