"""Time the example campaign's full report: a fresh simulated run of every test (16), then
``render_report`` on it (context, figures, HTML, PDF).

    python benchmarks/report.py            # prints: report: N pages, F figures, T s
    python benchmarks/report.py --keep     # keep the run folder and print where it is

Target (from the issue): under 20 s on the project's 2-core machines, aim 10 s. The run
itself (the simulations and their analysis) is timed apart and is not part of T; the
report's own simulations (the classical model beside each closed loop test) are, and so are
the figures' SVG, PNG and CSV files in the run folder's ``figures/``. On a shared machine
the wall time depends on the other processes: the CPU time of the report's process and of
its workers (the figures, their PNG and CSV copies) is printed too.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 20.0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keep", action="store_true", help="keep the run folder")
    args = parser.parse_args(argv)

    from campaign.report import render_report
    from campaign.runner import run_plan

    tmp = Path(tempfile.mkdtemp(prefix="bench-report-"))
    try:
        t0 = time.perf_counter()
        summary = run_plan(ROOT / "plans" / "example.yaml", out=tmp / "run")
        t_run = time.perf_counter() - t0
        print(f"run: {len(summary.results)} tests simulated and analysed, {t_run:.1f} s")
        stages = {}  # each stage's start

        def progress(stage, done, total, item=""):
            stages.setdefault(stage, time.perf_counter())

        t1 = time.perf_counter()
        c1, k1 = time.process_time(), os.times()
        out = render_report(summary.folder, progress=progress)
        t_report = time.perf_counter() - t1
        cpu = time.process_time() - c1
        k2 = os.times()
        children = (k2.children_user - k1.children_user) + (k2.children_system
                                                              - k1.children_system)
        starts = list(stages.items()) + [("end", t1 + t_report)]
        print("  " + ", ".join(f"{stage.lower()} {t_next - t:.1f} s" for (stage, t), (_, t_next)
                               in zip(starts, starts[1:], strict=False)))
        print(f"report: {out.pages} pages, {out.figures} figures, {t_report:.1f} s "
              f"(CPU: {cpu:.1f} s here, {children:.1f} s in the figure workers; "
              f"{len(list(out.figures_folder.iterdir())) - 1} files in {out.figures_folder.name}/)")
        print(f"target: < {TARGET_S:g} s: {'met' if t_report < TARGET_S else 'NOT met'}")
        if args.keep:
            print(f"run folder: {summary.folder}")
    finally:
        if not args.keep:
            shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
