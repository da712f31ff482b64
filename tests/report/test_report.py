"""The report of a run, read back from the PDF: chapters, contents, pages, figures, results."""

from __future__ import annotations

import json
import re

import pytest

from campaign.analysis.records import StepRecord
from campaign.errors import RunError
from campaign.plan import load_plan
from campaign.report import fmt_value, render_report
from campaign.report.chapters.tests import step_cells
from campaign.report.formatting import fmt_actual

CHAPTERS = ["Introduction", "Validating models", "Preparation before tests",
            "Hydraulic turbine model", "Speed governor model", "Tests", "Recommendations",
            "Conclusion"]

# the figures the methodology shows for each kind of test (our own count, independent of
# the report's code), and Figures 1-7 of the model chapters
PER_KIND = {"frequency_step": 3, "frequency_ramp": 3, "gate_ramp": 1, "frequency_sweep": 2,
            "sinus": 3, "load_step": 6}
MODEL_FIGURES = 7


def norm(text: str) -> str:
    return " ".join(text.split())


def expected_figures(plan) -> int:
    # Figure 21 of the methodology, the PSS and the excitation system, with a pss section
    return (MODEL_FIGURES + (1 if plan.pss is not None else 0)
            + sum(PER_KIND[t.disturbance.kind] + (2 if t.pss else 0) for t in plan.tests))


def contents_pages(pages):
    """Indices of the pages with leader dots (the table of contents, list of figures)."""
    return [i for i, p in enumerate(pages) if ". . . . . ." in p]


def test_every_chapter_and_test_section_is_there(trimmed_report):
    pages = [norm(p) for p in trimmed_report["pages"]]
    body = " ".join(p for i, p in enumerate(pages) if i not in contents_pages(pages))
    plan = load_plan(trimmed_report["run"] / "plan.yaml")
    for n, title in enumerate(CHAPTERS, start=1):
        assert f"{n} {title}" in body, title
    tests_chapter = CHAPTERS.index("Tests") + 1
    for k, t in enumerate(plan.tests, start=1):
        assert f"{tests_chapter}.{k} Test #{t.number}: {t.title}" in body
        for sub in ("Description", "Initial conditions", "Anticipated results",
                    "Actual results", "Discussion"):
            assert sub in body


def test_contents_page_numbers_are_where_the_sections_start(trimmed_report):
    pages = [norm(p) for p in trimmed_report["pages"]]
    toc_pages = contents_pages(pages)
    toc = " ".join(pages[i] for i in toc_pages)
    toc = toc.split("Table of illustrations")[0]
    entries = re.findall(r"(\d+(?:\.\d+)?) (.+?) (?:\. ){3,}\.? ?(\d+)", toc)
    assert len(entries) >= len(CHAPTERS) + 8
    first_body = max(toc_pages) + 1
    for number, title, page in entries:
        heading = f"{number} {title.strip()}"
        found = [i + 1 for i in range(first_body, len(pages)) if heading in pages[i]]
        assert found, heading
        assert found[0] == int(page), (heading, found[0], page)


def test_page_n_of_m_on_every_page(trimmed_report):
    pages = trimmed_report["pages"]
    assert trimmed_report["out"].pages == len(pages)
    for i, text in enumerate(pages, start=1):
        assert f"Page {i} of {len(pages)}" in text


def test_figure_count_is_what_the_run_implies(trimmed_report):
    pages = trimmed_report["pages"]
    plan = load_plan(trimmed_report["run"] / "plan.yaml")
    want = expected_figures(plan)
    assert trimmed_report["out"].figures == want
    body = [p for i, p in enumerate(pages) if i not in contents_pages([norm(x) for x in pages])]
    numbers = {int(n) for p in body for n in re.findall(r"^Figure (\d+): ", p, re.M)}
    assert numbers == set(range(1, want + 1))
    # every caption is numbered and listed in the table of illustrations
    lof = " ".join(norm(pages[i]) for i in contents_pages([norm(x) for x in pages]))
    assert f"Figure {want}: " in lof and f"Figure {want + 1}: " not in lof
    # the progress callback saw every figure, and the stages in their order
    seen = trimmed_report["progress"]
    assert [s for s, done, _ in seen if done == 0] == [
        "Reading the run", "Analysis", "HTML", "Figures", "Layout", "Writing the PDF"]
    assert [(d, t) for s, d, t in seen if s == "Figures"] == [(i, want) for i in range(want + 1)]


def test_actual_results_tables_carry_the_numbers_of_results_json(trimmed_report):
    text = norm(" ".join(trimmed_report["pages"]))
    results = json.loads((trimmed_report["run"] / "results.json").read_text())
    checked = 0
    for number, res in results["tests"].items():
        for e in res["expectations"]:
            if e["actual"] is not None:
                assert fmt_actual(e["metric"], e["actual"]) in text, (number, e["metric"])
                checked += 1
            else:  # not judged or not computed: the report says why
                assert e["reason"] and norm(e["reason"])[:40] in text, (number, e)
        wh = (res["figures"].get("water_hammer") or {}).get("TU_pelec")
        if wh and wh["depth_pu"]:
            assert fmt_value(wh["depth_pu"]) in text
        for sig, step in (res["figures"].get("step") or {}).items():
            if sig in ("freq_dev", "pid_out", "gate", "TU_pelec", "TU_pmec"):
                change = step_cells(StepRecord.model_validate(step))[2]
                assert change in text, (number, sig)
    assert checked >= 5
    assert "pass" in text
    assert "signal unit" not in text and "not judged" not in text  # the example judges all


def test_no_number_in_the_report_is_float_noise(trimmed_report):
    # the "-4.311e-16 pu", "-0.0000 pu", "2.22e-13 %" and "587 %" overshoots
    text = norm(" ".join(trimmed_report["pages"]))
    assert not re.search(r"\d e-1[0-9]|\de-1[0-9]", text)
    assert not re.search(r"[-−+]0\.0000\b", text)
    overshoots = [float(x) for x in re.findall(r"\b(\d+(?:\.\d+)?) %", text)]
    assert overshoots  # and none of the load steps' frequency reads hundreds of per cent
    results = json.loads((trimmed_report["run"] / "results.json").read_text())
    for res in results["tests"].values():
        for step in (res["figures"].get("step") or {}).values():
            assert step["overshoot_pct"] is None or step["overshoot_pct"] < 100


def test_values_below_no_load_are_flagged(trimmed_report):
    text = norm(" ".join(trimmed_report["pages"]))
    # Table 1's 10 % and 20 % strokes give a negative power on the plan's polynomials
    assert re.search(r"10\.0 -15\.2† -0\.089† -15\.73† -0\.166†", text)
    assert "† below no-load" in text


def test_a_preparation_item_is_flagged(trimmed_report):
    text = norm(" ".join(trimmed_report["pages"]))
    assert re.search(r"⚑ Source of the frequency/ ?speed signal to confirm on site", text)
    assert "items are flagged" in text


def test_the_discussion_stub_is_written_with_prompts_and_observations(trimmed_report):
    disc = trimmed_report["out"].discussion
    text = disc.read_text()
    plan = load_plan(trimmed_report["run"] / "plan.yaml")
    for t in plan.tests:
        assert f"## Test #{t.number}: {t.title}" in text
    assert "## Recommendations" in text and "## Conclusion" in text
    assert "Observe the water hammer effect" in text
    results = json.loads((trimmed_report["run"] / "results.json").read_text())
    assert results["tests"]["1"]["observations"][0] in text
    # the stub's text is in the report
    assert "water hammer" in norm(" ".join(trimmed_report["pages"]))


def test_kept_html_and_figures_are_vector(trimmed_report):
    out = trimmed_report["out"]
    assert out.html is not None and out.html.exists()
    html = out.html.read_text()
    srcs = re.findall(r'<img src="([^"]+)"', html)
    assert len(srcs) == out.figures
    for src in srcs:
        assert src.endswith(".svg")
        assert (out.html.parent / src).read_text().lstrip().startswith("<?xml")


def test_missing_run_folder(tmp_path):
    with pytest.raises(RunError, match="no such run folder"):
        render_report(tmp_path / "nope")
    with pytest.raises(RunError, match=r"not a run folder \(no manifest.json"):
        render_report(tmp_path)


def test_invalid_results(tiny_run):
    (tiny_run / "results.json").write_text("{not json")
    with pytest.raises(RunError, match=r"results.json:1: not valid JSON"):
        render_report(tiny_run)


# ------------------------------------------------------------------- the figures' files


def front_list(pages, title):
    """The text of a list of the front matter, from its title to the end of the contents
    pages."""
    texts = [norm(p) for p in pages]
    text = " ".join(texts[i] for i in contents_pages(texts))
    return text.split(title, 1)[1]


def list_of(pages, title, word):
    """The entries' numbers of a list of the front matter ("Figure N: ..." or "Table N:
    ..."); the next list's title ends it."""
    part = front_list(pages, title)
    for other in ("Table of illustrations", "List of tables"):
        part = part.split(other, 1)[0]
    return re.findall(rf"{word} (\d+): ", part)


def test_every_figure_is_saved_in_the_run_folder_as_svg_png_and_csv(trimmed_report):
    out = trimmed_report["out"]
    folder = out.figures_folder
    assert folder == trimmed_report["run"] / "figures"
    lof = list_of(trimmed_report["pages"], "Table of illustrations", "Figure")
    assert len(set(lof)) == out.figures  # every figure of the table of illustrations
    for suffix in ("svg", "png", "csv"):
        files = sorted(folder.glob(f"figure-*.{suffix}"))
        assert len(files) == out.figures, suffix
        assert [f.name[:9] for f in files] == [f"figure-{i:02d}" for i in
                                                range(1, out.figures + 1)]
    first = sorted(folder.glob("*.png"))[0].read_bytes()
    assert first.startswith(b"\x89PNG")
    # a CSV's header names its curves with their units
    (csv,) = folder.glob("figure-*-t1-pid-gate.csv")
    header = csv.read_text().splitlines()[0]
    assert header.startswith("Time [s],Stroke: PID output [%],Stroke: Gate stroke [%]")
    manifest = json.loads((trimmed_report["run"] / "manifest.json").read_text())
    (entry,) = manifest["reports"]
    assert entry["figures"] == "figures" and len(entry["figure_files"]) == 3 * out.figures


def test_one_colour_per_signal_in_every_figure_of_the_report(trimmed_report):
    from campaign.report.chapters.figure_list import FigureList
    from campaign.report.chapters.model_curves import ModelCurves
    from campaign.report.chapters.tests import tests_chapter
    from campaign.report.comparison_plots import BodeCurve, Overlay
    from campaign.report.discussion import parse_discussion
    from campaign.report.figures import Series
    from campaign.report.style import SIGNAL_COLORS
    from campaign.run_folder import open_run

    run = open_run(trimmed_report["run"])
    figures = FigureList()
    disc = parse_discussion(trimmed_report["out"].discussion, run.test_numbers)
    tests_chapter(run, disc, figures, ModelCurves(run))
    colours: dict[str, set] = {}

    def visit(x):
        if isinstance(x, (list, tuple)):
            for y in x:
                visit(y)
        elif isinstance(x, Overlay):
            visit([x.measured, x.filtered, *x.models])
        elif isinstance(x, (Series, BodeCurve)) and x.signal is not None:
            colours.setdefault(x.signal, set()).add(x.color)

    for job in figures.jobs:
        visit(list(job.make.args) + list(job.make.keywords.values()))
    assert {"freq_dev", "pid_out", "gate", "TU_pelec", "Sim_pmec"} <= set(colours)
    for signal, seen in colours.items():
        assert seen == {SIGNAL_COLORS[signal]}, signal


def test_the_pss_diagram_is_in_the_governor_chapter(trimmed_report):
    pages = [norm(p) for p in trimmed_report["pages"]]
    caption = "PSS and excitation system model in the closed loop (islanded mode) tests"
    body = [i for i, p in enumerate(pages) if i not in contents_pages(pages) and caption in p]
    assert body
    assert "Speed governor model" in pages[body[0]]


def test_the_list_of_tables_lists_every_table_caption(trimmed_report):
    html = trimmed_report["out"].html.read_text()
    captions = re.findall(r'<table id="[^"]+" class="numbered[^"]*">\s*<caption>(.*?)</caption>',
                          html, re.S)
    assert len(captions) > 20
    pages = trimmed_report["pages"]
    lot = list_of(pages, "List of tables", "Table")
    assert lot == [str(i) for i in range(1, len(captions) + 1)]
    text = front_list(pages, "List of tables")
    import html as h

    for c in captions:
        words = norm(re.sub("<[^>]+>", "", h.unescape(c)))
        assert words[:40] in text, words


def test_figure_references_are_words_not_run_on_lists(trimmed_report):
    text = norm(" ".join(trimmed_report["pages"]))
    assert not re.search(r"Figure \d+[A-Za-z]", text)  # "Figure 50compare"
    assert "The figures of this test:" in text
