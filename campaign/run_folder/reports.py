"""The reports made from a run: recorded in its manifest, found stale, known as the tool's own."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from .files import PLAN_COPY, RESULTS, VALIDATION, now_iso, sha256_file
from .history import update_manifest
from .reading import RunFolder


def report_inputs(folder: Path) -> dict:
    """The checksums of what a report is made from (results, validation, plan, discussion)."""
    out = {}
    for name in (RESULTS, VALIDATION, PLAN_COPY, "discussion.md"):
        p = folder / name
        out[name] = sha256_file(p) if p.is_file() else None
    return out


def _report_key(folder: Path, pdf: Path) -> str:
    pdf = pdf.resolve()
    root = folder.resolve()
    return str(pdf.relative_to(root)) if pdf.is_relative_to(root) else str(pdf)


def stale_reports(run: RunFolder) -> list[str]:
    """The reports recorded in the manifest that were made from other inputs than the
    folder holds now (a validation replaced, the discussion edited...)."""
    now = report_inputs(run.folder)
    out = []
    for r in run.manifest.get("reports") or []:
        made = r.get("made_from") or {}
        changed = [k for k, v in now.items() if made.get(k) != v]
        if changed:
            out.append(f"{r.get('pdf')} (made {r.get('created', '?')}) is stale: "
                       f"{', '.join(changed)} changed since")
    return out


def mark_stale_reports(folder: Path) -> list[str]:
    """Record in the manifest which of its reports are stale; returns their descriptions."""
    now = report_inputs(folder)
    lines = []

    def change(m):
        for r in m.get("reports") or []:
            made = r.get("made_from") or {}
            changed = [k for k, v in now.items() if made.get(k) != v]
            r["stale"] = bool(changed)
            r["changed_since"] = changed
            if changed:
                lines.append(f"{r.get('pdf')} is now stale ({', '.join(changed)} changed)")
    update_manifest(folder, change)
    return lines


def own_file(run: RunFolder, path: Path) -> bool:
    """Whether ``path`` is a file the tool wrote for this run and that nobody changed since."""
    if not path.is_file():
        return False
    key = _report_key(run.folder, path)
    sha = None
    for r in run.manifest.get("reports") or []:
        for kind in ("pdf", "html"):
            if r.get(kind) == key:
                sha = r.get(f"{kind}_sha256")
    return sha is not None and sha256_file(path) == sha


ASSETS_MARK = ".campaign-figures"
"""A file in a kept report's figure folder: the tool made that folder and may replace it."""


FIGURE_SUFFIXES = (".svg", ".png", ".csv")
"""What a figure folder holds: each figure as SVG and PNG, and the CSV of its curves."""


def own_assets(path: Path) -> bool:
    """Whether a figure folder is one the tool made (its mark, and only figures in it)."""
    if not (path / ASSETS_MARK).is_file():
        return False
    return all(p.name == ASSETS_MARK or (p.is_file() and p.suffix in FIGURE_SUFFIXES)
               for p in path.iterdir())


def figures_folder(pdf: Path) -> Path:
    """The folder of a report's figures, beside its PDF: ``figures/`` for ``report.pdf``,
    ``<stem>-figures/`` for another name (two reports of a run keep their own)."""
    pdf = Path(pdf)
    return pdf.parent / ("figures" if pdf.stem == "report" else f"{pdf.stem}-figures")


def publish_figures(made: Path, dest: Path, mark: str) -> list[str]:
    """Put the figures made in ``made`` (their SVG, PNG and CSV) in ``dest`` whole: copied
    beside it first, then swapped in, so that ``dest`` is either the earlier report's
    figures or this one's, never a mix or half of them. Returns the files' names.

    Raises
    ------
    OSError
        When the copy or the swap fails (the earlier figures are then left as they were).
    """
    names = sorted(p.name for p in made.iterdir() if p.is_file() and p.suffix in FIGURE_SUFFIXES)
    tmp = dest.with_name(f".{dest.name}.{os.getpid()}.tmp")
    old = dest.with_name(f".{dest.name}.{os.getpid()}.old")
    try:
        if tmp.exists():
            shutil.rmtree(tmp)
        tmp.mkdir()
        for name in names:
            shutil.copyfile(made / name, tmp / name)
        (tmp / ASSETS_MARK).write_text(mark + "\n")
        if dest.exists():
            os.replace(dest, old)
        os.replace(tmp, dest)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        if old.exists() and not dest.exists():
            os.replace(old, dest)
        raise
    shutil.rmtree(old, ignore_errors=True)
    return names


def record_report(folder: Path, pdf: Path, html: Path | None, figures: Path | None = None,
                  figure_files: list[str] | None = None) -> None:
    """Record a report just written in the manifest (what it was made from, its checksum,
    the folder of its figures and their files)."""
    entry = {
        "pdf": _report_key(folder, pdf),
        "pdf_sha256": sha256_file(pdf),
        "html": None if html is None else _report_key(folder, html),
        "html_sha256": None if html is None else sha256_file(html),
        "figures": None if figures is None else _report_key(folder, figures),
        "figure_files": list(figure_files or []),
        "created": now_iso(),
        "made_from": report_inputs(folder),
        "stale": False,
    }

    def change(m):
        reports = [r for r in (m.get("reports") or []) if r.get("pdf") != entry["pdf"]]
        m["reports"] = reports + [entry]
    update_manifest(folder, change)
