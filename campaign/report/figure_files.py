"""The report's figure files: every figure of the figure list drawn once and saved as
``figure-NN-<id>.svg`` (what the PDF shows), ``.png`` and ``.csv`` (the curves it plots,
with their units), by forked worker processes when there is more than one CPU, the PNG and
CSV copies optionally in the background while the PDF is laid out (:func:`make_figures`,
:func:`wait_png`). :func:`campaign.report.render.render_report` publishes the folder.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..progress import Progress, no_progress
from .errors import ReportError


def make_figures(jobs, folder: Path, progress: Progress | None = None,
                 workers: int | None = None, background_png: bool = False):
    """Make every figure once and save it in ``folder`` as ``figure-NN-<id>.svg`` (what the
    PDF shows), ``.png`` and ``.csv`` (the curves it plots, with their units).

    With more than one CPU the figures are made by forked worker processes (they inherit
    the data; nothing is pickled but the job's index), otherwise here. With
    ``background_png`` their PNG and CSV copies are written by one forked process while the
    caller lays out the PDF (from the figures made here, or made again there): call
    :func:`wait_png` on what this returns before using the folder. ``progress`` is told the stage ``"Figures"``, one call per figure made (see
    :mod:`campaign.progress`).
    """
    from .style import save_svg

    progress = progress or no_progress
    folder.mkdir(parents=True, exist_ok=True)
    total = len(jobs)
    assign_files(jobs, folder)
    progress("Figures", 0, total)
    if workers is None:
        workers = max(1, min(os.cpu_count() or 1, 4))
    fork = hasattr(os, "fork")
    if workers > 1 and total > 4 and fork:
        _make_parallel(jobs, folder, progress, workers, copies=not background_png)
        if not background_png:
            return None
        # the copies: the figures made again by one process while the PDF is laid out
        made = [(job.make, folder / f"{_stem(job, i)}.svg") for i, job in enumerate(jobs, 1)]
    else:
        made = []
        for i, job in enumerate(jobs, start=1):
            fig = job.make()
            svg = folder / f"{_stem(job, i)}.svg"
            save_svg(fig, svg)
            made.append((fig, svg))
            progress("Figures", i, total, job.caption)
    if background_png and fork:
        import multiprocessing as mp

        writer = mp.get_context("fork").Process(target=_save_copies, args=(made,), daemon=True)
        writer.start()
        return writer
    _save_copies(made)
    return None


def _save_copies(made) -> None:
    """Save each (figure, or the function that makes it; its SVG's path) as PNG and as the
    CSV of its curves beside its SVG."""
    from .style import save_png, write_curves_csv

    for fig, svg in made:
        fig = fig() if callable(fig) else fig
        save_png(fig, svg.with_suffix(".png"))
        write_curves_csv(fig, svg.with_suffix(".csv"))


def wait_png(writer, cancel: bool = False) -> None:
    """Wait for the PNG copies :func:`make_figures` writes in the background (``cancel``:
    stop it, the report failed).

    Raises
    ------
    ReportError
        When the PNG copies could not be written.
    """
    if writer is None:
        return
    if cancel:
        writer.kill()
        writer.join()
        return
    writer.join()
    if writer.exitcode != 0:
        raise ReportError(f"the figures' PNG copies could not be written (exit code "
                          f"{writer.exitcode})")


def _stem(job, i: int) -> str:
    """A figure's file name without suffix: ``figure-NN-<id>`` (NN its number)."""
    stem = getattr(job, "stem", None)
    if stem and getattr(job, "number", 0) == i:
        return stem
    return f"figure-{i:02d}"


def assign_files(jobs, folder: Path) -> None:
    """Name each figure's file (``<folder name>/figure-NN-<id>.svg``, relative to the base
    URL)."""
    for i, job in enumerate(jobs, start=1):
        job.file = f"{folder.name}/{_stem(job, i)}.svg"


_JOBS: list = []


def _make_one(i: int, path: str, copies: bool = True) -> int:
    from .style import save_svg

    fig = _JOBS[i].make()
    save_svg(fig, path)
    if copies:
        _save_copies([(fig, Path(path))])
    return i


def _make_parallel(jobs, folder, progress, workers, copies: bool = True):
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    global _JOBS
    _JOBS = jobs
    done = 0
    try:
        with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("fork")) as pool:
            futures = [pool.submit(_make_one, i, str(folder / f"{_stem(jobs[i], i + 1)}.svg"),
                                   copies)
                       for i in range(len(jobs))]
            for fut in as_completed(futures):
                i = fut.result()
                done += 1
                progress("Figures", done, len(jobs), jobs[i].caption)
    finally:
        _JOBS = []
