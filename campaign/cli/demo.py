"""``campaign demo``: the bundled example on the simulator and on its bench recordings, with
both reports."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.text import Text

from .outcome import _outcome
from .output import _emit_json, _plural, _print, _report_json, console
from .progress import ProgressLine
from .run import render_run, run_json
from .validate import render_validation


def example_plan() -> Path:
    """The bundled example plan (the methodology's example unit)."""
    from ..report.demo import example_plan as bundled

    return bundled()


def export_line(export: dict) -> tuple:
    """The export in one line: the model, its verdict on the tests, where it was written."""
    failed = [f"#{f['test']}" for f in export.get("failures", [])]
    verdict = ("within the plan's tolerances on every test" if export.get("within") else
               f"beyond the plan's tolerances in test(s) {', '.join(failed)} (the report's "
               "'Exported model' chapter says why)")
    words = {"psse": "PSS/E", "pslf": "PSLF", "cim": "CIM"}
    names = ", ".join(f"{words.get(k, k)} {v}" for k, v in export.get("names", {}).items())
    return ("Exported: ", (export["model"], "bold"), f" ({names}), {verdict}; written to ",
            str(export.get("folder")))


def demo_json(demo) -> dict:
    """What ``campaign demo --json`` prints: the folder, each run's and report's summary."""
    return {"folder": str(demo.folder), "plan": str(demo.plan),
            "runs": {source: run_json(s) for source, s in demo.runs.items()},
            "validation": demo.validation,
            "export": demo.export,
            "reports": {source: _report_json(r) for source, r in demo.reports.items()},
            "notes": list(demo.notes)}


def demo_cmd(
    out: Path | None = typer.Option(None, metavar="DIR", help="Folder to create for the demo "
                                    "(must not exist); runs/demo-<time> if absent."),
    as_json: bool = typer.Option(False, "--json", help="Print both runs' and reports' "
                                 "summaries as JSON."),
):
    """Run the bundled example on the simulator and its bench recordings, validate the bench
    run, render both reports."""
    with _outcome():
        plan = example_plan()
        if not as_json:
            _print(console, "Example plan: ", str(plan))
        with ProgressLine() as bar:
            from ..report.demo import run_demo

            demo = run_demo(out, progress=bar, plan=plan)
        data = demo_json(demo)
        if as_json:
            _emit_json(data)
            return
        for source, run in data["runs"].items():
            console.rule(Text(f"{'Simulated' if source == 'sim' else 'Bench'} run"))
            render_run(run, console)
        if demo.validation is not None:
            console.rule(Text("Validation of the bench run"))
            render_validation(demo.validation, console)
        if demo.export is not None:
            console.rule(Text("Export of the validated model"))
            _print(console, *export_line(demo.export))
        for source, rep in demo.reports.items():
            _print(console, f"{'Simulation' if source == 'sim' else 'Bench'} report: ",
                   (str(rep.pdf), "bold"), f" ({_plural(rep.pages, 'page')})")
