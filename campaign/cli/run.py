"""``campaign run``: a plan's tests run, analysed and judged into a run folder."""

from __future__ import annotations

import enum
from pathlib import Path

import typer
from rich.console import Console
from rich.text import Text

from .core import _parse_tests
from .outcome import _outcome
from .output import Col, _emit_json, _plural, _print, console, fit_table
from .progress import ProgressLine


class Source(str, enum.Enum):
    """Where a run's traces come from."""

    sim = "sim"
    bench = "bench"


VERDICT_STYLE = {"pass": "green", "fail": "bold red", "not computed": "yellow",
                 "not judged": "dim"}


def run_json(summary) -> dict:
    """What ``campaign run --json`` prints: the folder, each test's analysis, the skipped."""
    from ..results_io import to_json

    return {"folder": str(summary.folder),
            "tests": {str(n): to_json(a) for n, a in summary.analyses.items()},
            "skipped": summary.skipped}


def render_run(data: dict, out: Console) -> None:
    """The anticipated-against-actual table of a run (:func:`run_json`'s, each test's
    results as ``results.json`` holds them), its tally and its folder."""
    from ..analysis.records import TestResult
    from ..report.formatting import fmt_actual, fmt_expected
    from ..results_io import from_json

    rows, counts = [], {}
    for number, res in data["tests"].items():
        for e in from_json(TestResult, res).expectations:
            counts[e.verdict] = counts.get(e.verdict, 0) + 1
            metric = "" if e.metric is None else f"{e.metric}({e.signal or ''})"
            if e.metric is not None and e.frequency_hz is not None:
                metric += f" at {e.frequency_hz:g} Hz"
            unit = f" {e.unit}" if e.unit and e.unit not in ("yes/no",) else ""
            expected = fmt_expected(e) + (unit if e.metric is not None else "")
            actual = fmt_actual(e.metric, e.actual) + (unit if e.actual is not None else "")
            verdict = Text(e.verdict, style=VERDICT_STYLE.get(e.verdict, ""))
            if e.reason and e.verdict in ("not judged", "not computed"):
                verdict.append(f": {e.reason}", style="dim")
            rows.append((number, e.text or "", metric, expected, actual, verdict))

    def col(i, header, **kw):
        return Col(header, [r[i] for r in rows], **kw)

    def stacked():
        cells = []
        for r in rows:
            cell = Text(r[1])
            if r[2]:
                cell.append(("\n" if r[1] else "") + r[2], style="cyan")
            cells.append(cell)
        return Col("anticipated / metric", cells, wrap=True, cap=None)

    number = col(0, "#", justify="right")
    tail = [col(3, "expected", justify="right", drop=2), col(4, "actual", justify="right"),
            col(5, "verdict", wrap=True, cap=16)]
    out.print(fit_table("Anticipated and actual results", [
        [number, col(1, "anticipated", wrap=True, cap=16), col(2, "metric"), *tail],
        [number, stacked(), *tail],
    ], out.width))
    tally = ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
    _print(out, _plural(len(data["tests"]), "test"), f": {tally}" if tally else "")
    if data["skipped"]:
        _print(out, "Skipped (no recording): #" + ", #".join(map(str, data["skipped"])))
    _print(out, "Run folder: ", (data["folder"], "bold"))


def run_cmd(
    plan: Path = typer.Argument(..., metavar="PLAN", help="The plan's YAML file, or a run "
                                "folder to run again from its own plan and input copies."),
    source: Source = typer.Option(
        Source.sim, help="Where the traces come from: sim (the simulator) or bench (the "
        "recordings the plan's tests declare; tests without one are skipped)."),
    out: Path | None = typer.Option(None, metavar="RUN_DIR", help="Run folder to create "
                                    "(must not exist); runs/<plan>-<time> if absent."),
    tests: str | None = typer.Option(None, metavar="N,N...", help="Test numbers to run, "
                                     "e.g. 1,4 (all if absent)."),
    as_json: bool = typer.Option(False, "--json", help="Print the run's summary as JSON."),
):
    """Run a plan's tests, analyse them, judge the anticipated results, write the run folder."""
    with _outcome():
        with ProgressLine() as bar:
            from ..runner import run_plan

            summary = run_plan(plan, out=out, source=source.value, tests=_parse_tests(tests),
                               progress=bar)
        data = run_json(summary)
        if as_json:
            _emit_json(data)
        else:
            render_run(data, console)
