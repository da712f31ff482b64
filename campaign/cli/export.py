"""``campaign export``: the validated model as a stability program's standard governor model."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.console import Console
from rich.text import Text

from .outcome import _outcome
from .output import Col, _bullets, _emit_json, _print, console, fit_table, percent

PROGRAM_WORDS = {"psse": "PSS/E", "pslf": "PSLF", "cim": "CIM"}


def _value(x) -> str:
    return "-" if x is None else f"{x:.6g}"


def render_export(result: dict, out: Console) -> None:
    """The parameter table as each program reads it, the windowed errors of the standard
    model against the tests with the verdict, and why the failing tests fail."""
    progs = result["formats"]
    names = result["names"]
    rows = result["parameters"]
    _print(out, "Model: ", (result["model"], "bold"), " (",
           ", ".join(f"{PROGRAM_WORDS[p]} {names[p]}" for p in progs), ")")
    cols = [Col("CON", [r["name"] for r in rows]),
            Col("meaning", [r["description"] for r in rows], wrap=True, drop=3, cap=18)]
    for p in progs:
        if p != "psse":
            cols.append(Col(PROGRAM_WORDS[p], [
                r["programs"][p]["name"] if p in r["programs"] else "-" for r in rows],
                drop=2))
        cols.append(Col(f"{PROGRAM_WORDS[p]} value", [
            _value(r["programs"].get(p, {}).get("value")) for r in rows], justify="right"))
    cols.append(Col("base (PSS/E)", [r["programs"].get("psse", r["programs"].get(
        progs[0], {})).get("base", "-") for r in rows], wrap=True, drop=1, cap=14))
    cols.append(Col("fitted", ["yes" if r["fitted"] else "" for r in rows], drop=4))
    out.print(fit_table("Parameters as the programs read them", [cols], out.width))
    errors = []
    for n, by_sig in result["tests"].items():
        for sig, j in by_sig.items():
            errors.append((n, sig, j["standard"], j["validated"]))
    out.print(fit_table("IEC 61400-27-2 windowed errors against the tests (standard model; "
                        "validated model)", [[
                            Col("#", [n for n, *_ in errors], justify="right"),
                            Col("signal", [s for _, s, *_ in errors]),
                            Col("transient MAE", [percent(j["transient_mae"], 1)
                                                  if j["transient_mae"] is not None else "-"
                                                  for *_, j, _ in errors], justify="right"),
                            Col("steady ME", [percent(j["steady_me"], 1)
                                              if j["steady_me"] is not None else "-"
                                              for *_, j, _ in errors], justify="right"),
                            Col("max error", [percent(j["max_error"], 1)
                                              for *_, j, _ in errors], justify="right"),
                            Col("verdict", ["within" if j["within"] else "beyond"
                                            for *_, j, _ in errors]),
                            Col("validated", ["within" if v["within"] else "beyond"
                                              for *_, v in errors], drop=1),
                        ]], out.width))
    fit = result["fit"]
    _print(out, "Fit: ", f"{fit['evaluations']} evaluations in {fit['seconds']:.1f} s, cost "
           f"{fit['cost_start']:.3g} -> {fit['cost']:.3g} ({fit['message']})")
    if result["within"]:
        _print(out, "Verdict: ", ("within the plan's tolerances on every test", "green"))
    else:
        bad = ", ".join(f"#{f['test']}" for f in result["failures"])
        _print(out, "Verdict: ", (f"beyond the plan's tolerances in test(s) {bad}",
                                  "bold yellow"))
        for f in result["failures"]:
            what = "; ".join(f"{s}: {', '.join(v)}" for s, v in f["signals"].items())
            _bullets(out, Text(f"#{f['test']}", style="yellow"),
                     [what] + [f"why: {r}" for r in f["reasons"] or [
                         "none of the standard model's known limitations applies: the fit's "
                         "compromise across the tests"]])
    _print(out, "Written: ", ", ".join(result["files"]))


def export_cmd(
    run_dir: Path = typer.Argument(..., metavar="RUN_DIR", help="A validated bench run folder "
                                   "(campaign validate RUN_DIR)."),
    model: str = typer.Option(..., "--model", metavar="NAME", help="The standard model: hygov "
                              "(PSS/E HYGOV, PSLF hygov, CIM GovHydro1) or wpidhy (PSS/E "
                              "WPIDHY, CIM GovHydroWPID)."),
    fmt: str = typer.Option("all", "--format", metavar="FORMAT", help="psse (.dyr), pslf "
                            "(.dyd), cim (RDF/XML) or all."),
    out: Path | None = typer.Option(None, "--out", metavar="FILE", help="Write the one format "
                                    "there (must not exist); RUN_DIR/export/ otherwise "
                                    "(export-2/, export-3/... if taken)."),
    as_json: bool = typer.Option(False, "--json", help="Print what export.json holds."),
):
    """Fit a standard governor-turbine model to the validated model and write its records."""
    with _outcome():
        from .progress import ProgressLine

        with ProgressLine() as bar:
            from ..export.export import export_run

            result = export_run(run_dir, model=model, fmt=fmt, out=out, progress=bar)
        if as_json:
            _emit_json(result)
        else:
            render_export(result, console)
