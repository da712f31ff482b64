"""``campaign validate``: a bench run replayed on the plan's model, which is extended and
calibrated where it differs; several run folders validated side by side, on this machine's
cores or a Dask cluster (:mod:`campaign.validation.fleet`)."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.console import Console
from rich.text import Text

from ..errors import CampaignError
from .core import _parse_tests
from .outcome import _outcome
from .output import (
    Col,
    _bullets,
    _emit_json,
    _plural,
    _print,
    _say,
    console,
    fit_table,
    percent,
)
from .progress import ProgressLine

WHY_NOT = (("dropped", "no: dropped"),
           ("not distinguishable from a modelling convention", "no: convention"),
           ("uncertainties from", "no: not significant"),
           ("changes no judged figure", "no: immaterial"), ("leads the model", "no: contradicted"),
           ("no point of its range removes", "no: screened"), ("the noise's", "no: noise"),
           ("no point of its range can", "no: unstable"), ("cannot be simulated", "no: unstable"),
           ("information criterion", "no: BIC"), ("removes", "no: share"),
           ("lowers no signal", "no: noise"), ("held-out", "no: held-out"),
           ("differs from test", "no: varies"), ("edge of its physical range", "no: bound"),
           ("a calibration of", "no: calibration"))
"""The first reason a hypothesis was not kept, in a word for the terminal's table."""


def _why_not(reasons) -> str:
    for r in reasons:
        for start, word in WHY_NOT:
            if start in r:
                return word
    return "no: implausible" if reasons else ""


def render_validation(result: dict, out: Console) -> None:
    """The verdict, findings, warnings, NRMSE per test and signal, the hypotheses tried, of
    a validation as ``validation.json`` holds it."""
    from ..results_io import from_json
    from ..validation.records import Validation

    v = from_json(Validation, result)
    style = {"extended": "bold green", "adequate": "green", "unexplained": "bold yellow"}
    _print(out, "Verdict: ", (v.verdict, style.get(v.verdict, "")))
    _bullets(out, Text("-"), v.findings)
    _bullets(out, Text("warning:", style="yellow"), v.warnings)
    rows = [(str(n), sig, e) for n, sigs in v.change_nrmse.items() for sig, e in sigs.items()]
    cols = [Col("#", [n for n, _, _ in rows], justify="right"),
            Col("signal", [s for _, s, _ in rows]),
            Col("plan", [percent(e.baseline) for *_, e in rows], justify="right")]
    if v.causes:  # without a cause the extended model is the plan's: no gain to show
        cols += [Col("extended", [percent(e.extended) for *_, e in rows], justify="right"),
                 Col("gain", [percent(e.baseline - e.extended, signed=True) for *_, e in rows],
                     justify="right")]
    out.print(fit_table("NRMSE: plan's model, extended model" if v.causes else
                        "NRMSE: plan's model", [cols], out.width))
    pairs = [(n, sig, j) for n, sigs in v.judgement.items() for sig, j in sigs.items()]
    if pairs:
        inside = sum(j.baseline.within for *_, j in pairs)
        line = f"{inside} of {len(pairs)} test signals within the tolerance on the plan's model"
        if v.causes:
            line += f", {sum(j.extended.within for *_, j in pairs)} on the extended model"
        _print(out, "Tolerance: ", line)
        _bullets(out, Text("remainder:", style="yellow"),
                 [f"Test #{r.test} {r.signal}: {'; '.join(r.failed)}" for r in v.remainder[:6]])
    if v.identified:
        def num(x, unit):
            return "-" if x is None or x != x else f"{x:.4g}"

        ids = v.identified
        out.print(fit_table("What the records identify (measured alike on the models)", [[
            Col("figure", [f"{x.words} [{x.unit}]" for x in ids], wrap=True),
            Col("measured", [num(x.value, x.unit) + ("" if x.std is None or x.std != x.std
                                                     else f" ± {x.std:.2g}") for x in ids],
                justify="right"),
            Col("plan's model", [num(x.plan, x.unit) for x in ids], justify="right"),
            Col("extended", [num(x.extended, x.unit) for x in ids], justify="right"),
        ]], out.width))
        _bullets(out, Text("not identified:", style="yellow"),
                 [f"{x.words}: {x.note}" for x in ids if x.note])
    ranking = v.ranking
    if not ranking:
        _print(out, "Hypotheses tried: none (the plan's model is within the noise)"
               if v.verdict == "adequate" else "Hypotheses tried: none")
    else:
        params = [[f"{k}={x:.4g}" for k, x in r.parameters.items()] for r in ranking]
        head = [Col("round", [str(r.round) for r in ranking], justify="right", drop=3)]
        tail = [
            Col("ΔBIC", [f"{r.delta_bic:.0f}" if r.delta_bic is not None else "-"
                         for r in ranking], justify="right"),
            Col("removed", [percent(r.residual_share_removed, 0) for r in ranking],
                justify="right", drop=2),
            Col("cross-val.", [r.cross_validation if not r.cross_validation.endswith("/0")
                               else "-" for r in ranking], justify="right", drop=1),
            Col("kept", ["yes" if r.kept else _why_not(r.reasons) for r in ranking]),
        ]
        name = Col("hypothesis", [r.name for r in ranking])
        stacked = Col("hypothesis / parameters", [  # 'name = value' wraps before the '='
            Text(r.name) + Text("".join(f"\n {p.replace('=', ' = ')}" for p in ps),
                                style="cyan")
            for r, ps in zip(ranking, params, strict=True)], wrap=True, cap=None)
        out.print(fit_table("Hypotheses tried", [
            [*head, name, *tail, Col("parameters", [", ".join(p) for p in params],
                                     wrap=True, cap=None)],
            [*head, stacked, *tail],
        ], out.width))
    if any(r.delta_bic is None and r.parameters for r in ranking):
        _print(out, "A hypothesis without ΔBIC was stopped by the screening: its parameters "
               "are its grid's best point, not fitted.")
    written = [str(Path(v.run) / "validation.json")]
    if v.extended_plan:
        written.append(v.extended_plan)
    _print(out, "Written: ", ", ".join(written))
    if v.replaced:
        _print(out, "Earlier validation: ", v.replaced)
    _bullets(out, Text("stale:", style="yellow"), v.stale_reports)


def _causes(result: dict) -> str:
    """A validation's causes with their fitted values, for one cell of the fleet's table."""
    return "; ".join(f"{c['name']}: " + ", ".join(f"{k}={x:.4g}"
                                                  for k, x in c["parameters"].items())
                     for c in result["causes"])


def render_fleet(results, out: Console) -> None:
    """One row per run folder of a fleet (:func:`campaign.validation.fleet.validate_runs`):
    its verdict and causes, or ``error`` for a run that could not be validated."""
    style = {"extended": "bold green", "adequate": "green", "unexplained": "bold yellow"}
    verdicts = [Text("error", style="bold red") if r.result is None else
                Text(r.result["verdict"], style=style.get(r.result["verdict"], ""))
                for r in results]
    out.print(fit_table(f"Validation of {len(results)} run folders", [[
        Col("run folder", [str(r.run_dir) for r in results], wrap=True, cap=None),
        Col("verdict", verdicts),
        Col("causes", ["" if r.result is None else _causes(r.result) or "-"
                       for r in results], wrap=True, cap=None),
    ]], out.width))
    ok = sum(r.error is None for r in results)
    _print(out, "Written: ", f"validation.json in {_plural(ok, 'run folder')}"
           + (f"; {len(results) - ok} could not be validated" if ok < len(results) else ""))


def validate_cmd(
    run_dirs: list[Path] = typer.Argument(..., metavar="RUN_DIR", help="Bench run folders "
                                          "(campaign run PLAN --source bench); several are "
                                          "validated side by side."),
    tests: str | None = typer.Option(None, metavar="N,N...", help="Test numbers to use, "
                                     "e.g. 1,2,3,4 (all if absent), in every run folder."),
    write_plan: Path | None = typer.Option(None, "--write-plan", metavar="PLAN",
                                           help="Write the plan with the fitted extensions "
                                           "here (must not exist; one run folder only)."),
    scheduler: str | None = typer.Option(None, "--scheduler", metavar="ADDRESS",
                                         help="Validate on a Dask cluster, e.g. "
                                         "tcp://10.0.0.5:8786 (the extra 'fleet': "
                                         "distributed); its workers must see the run folders "
                                         "at the same paths."),
    workers: int | None = typer.Option(None, "--workers", metavar="N",
                                       help="Processes on this machine: run folders "
                                       "validated side by side, or one run's hypotheses "
                                       "fitted side by side (every core if absent)."),
    as_json: bool = typer.Option(False, "--json", help="Print validation.json (several run "
                                 "folders: a list of run, validation and error)."),
):
    """Replay bench runs on their plan's model, name what it gets wrong, extend and calibrate
    it."""
    with _outcome():
        run_dir = run_dirs[0]
        if workers is not None and workers < 1:
            raise CampaignError(f"--workers {workers}: expected at least 1 process")
        if scheduler is not None and workers is not None:
            raise CampaignError("--workers counts this machine's processes; with --scheduler "
                                "the cluster's workers validate: give one or the other")
        if len(run_dirs) > 1:
            if write_plan is not None:
                raise CampaignError(f"--write-plan takes one run folder "
                                    f"({len(run_dirs)} given)")
            _validate_fleet(run_dirs, _parse_tests(tests), scheduler, workers, as_json)
            return
        with ProgressLine() as bar:
            if scheduler is None:
                from ..validation.validate import validate_run

                result = validate_run(run_dir, tests=_parse_tests(tests),
                                      write_plan=write_plan, progress=bar, workers=workers)
            else:
                result = _validate_on_cluster(run_dir, _parse_tests(tests), write_plan,
                                              scheduler, bar)
        if as_json:
            _emit_json(result)
        else:
            render_validation(result, console)


def _validate_on_cluster(run_dir: Path, tests, write_plan: Path | None, scheduler: str,
                         bar) -> dict:
    """One run folder validated by one job on the cluster; its errors raised here."""
    from functools import partial

    from ..validation.fleet import map_jobs
    from ..validation.validate import validate_run

    job = partial(validate_run, tests=tests, workers=1,
                  write_plan=None if write_plan is None else write_plan.absolute())
    [(_, result)] = map_jobs(job, [run_dir.absolute()], scheduler=scheduler, progress=bar,
                             stage="Validating runs")
    return result


def _validate_fleet(run_dirs: list[Path], tests, scheduler: str | None,
                    workers: int | None, as_json: bool) -> None:
    """Several run folders: the table (or JSON list), one line on stderr per run folder that
    could not be validated, and exit code 2 if there was one."""
    from ..validation.fleet import validate_runs

    with ProgressLine() as bar:
        results = validate_runs(run_dirs, tests, scheduler=scheduler, workers=workers,
                                progress=bar)
    if as_json:
        _emit_json([{"run": str(r.run_dir), "validation": r.result, "error": r.error}
                    for r in results])
    else:
        render_fleet(results, console)
    failed = [r for r in results if r.error is not None]
    for r in failed:  # the run folder named once, in front
        named = r.error.startswith(f"{r.run_dir}:")
        _say(("error:", "bold red"), " ", r.error if named else f"{r.run_dir}: {r.error}")
    if failed:
        raise typer.Exit(2)
