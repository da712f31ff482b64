"""The ``campaign`` command line: each command parses, calls one library function, renders."""

from __future__ import annotations

import json
import sys
from contextlib import contextmanager
from pathlib import Path

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from .errors import CampaignError, SimulationError

app = typer.Typer(
    no_args_is_help=True,
    add_completion=False,
    help="Speed-governor test campaigns for hydro units: plan, run, validate, report.",
)
console = Console()
err_console = Console(stderr=True)


@contextmanager
def _user_errors():
    """Turn the library's errors into one line on stderr and exit code 2."""
    try:
        yield
    except CampaignError as exc:
        err_console.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False,
                          soft_wrap=True)
        raise typer.Exit(2) from None
    except KeyboardInterrupt:
        err_console.print("interrupted")
        raise typer.Exit(130) from None


def _progress():
    return Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total}"),
        TimeElapsedColumn(),
        console=err_console,
        disable=not sys.stderr.isatty(),
        transient=True,
    )


def _parse_tests(tests: str | None) -> list[int] | None:
    if tests is None:
        return None
    try:
        numbers = [int(x.strip().lstrip("#")) for x in tests.split(",") if x.strip()]
    except ValueError:
        numbers = []
    if not numbers:
        raise CampaignError(
            f"--tests {tests!r}: expected test numbers separated by commas, e.g. 1,4"
        )
    return numbers


def plan_summary(plan_path: Path) -> dict:
    """Validate a plan and compute what the summary shows (used by ``campaign plan``)."""
    from .plan import load_plan
    from .simulator import initial_conditions

    plan = load_plan(plan_path)
    u = plan.unit
    tests = []
    for t in plan.tests:
        try:
            ic, _ = initial_conditions(plan, t)
        except SimulationError as exc:
            raise SimulationError(f"{plan_path}: {exc}") from None
        tests.append({
            "number": t.number,
            "title": t.title,
            "mode": t.mode,
            "feedback": t.feedback or plan.governor.feedback,
            "disturbance": t.disturbance.kind,
            "day": t.day,
            "duration_s": t.duration_s,
            "power_mw": ic.power_mw,
            "gross_head_m": ic.gross_head_m,
            "stroke_pct_planned": ic.stroke_pct_planned,
            "stroke_pct_computed": ic.stroke_pct,
            "net_head_m": ic.net_head_m,
            "flow_m3s": ic.flow_m3s,
            "pss": t.pss,
            "anticipated": len(t.anticipated),
        })
    return {
        "plan": str(plan_path),
        "campaign": plan.campaign.model_dump(mode="json"),
        "unit": {
            "rated_mva": u.rated_mva,
            "rated_turbine_power_mw": u.rated_turbine_power_mw,
            "rated_net_head_m": u.rated_net_head_m,
            "rated_flow_m3s": u.rated_flow_m3s,
            "rated_efficiency_pu": u.rated_efficiency_pu,
            "gross_head_m": u.gross_head_m,
            "head_loss_at_rated_flow_m": u.head_loss_at_rated_flow_m,
            "water_starting_time_s": u.tw_s,
            "water_starting_time_source": "stated" if u.water_starting_time_s else "Equation 1",
            "inertia_constant_s": u.inertia_constant_s,
            "characteristics": "polynomial" if u.characteristics.polynomial else "table",
        },
        "tests": tests,
    }


@app.command("plan")
def plan_cmd(
    plan: Path = typer.Argument(..., help="The plan's YAML file."),
    as_json: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
    print_: bool = typer.Option(False, "--print", help="Write the daily planning printout "
                                "(PDF): one page per test day."),
    out: Path | None = typer.Argument(None, help="With --print: the PDF to write "
                                      "(<plan>-planning.pdf if absent)."),
    templates: Path | None = typer.Option(None, help="A folder of templates in front of the "
                                          "defaults (with --print)."),
    html: bool = typer.Option(False, "--html", help="Keep the intermediate HTML (with --print)."),
):
    """Validate a plan and print its preparation data, tests and computed initial conditions."""
    with _user_errors():
        summary = plan_summary(plan)
        if print_:
            from .report import render_planning
            from .report.planning import default_planning_pdf

            target = out or default_planning_pdf(plan)
            if target.exists():
                raise CampaignError(f"{target}: exists already; not overwritten (give another "
                                    "file name)")
            result = render_planning(plan, target, templates_dir=templates, keep_html=html)
            console.print(f"Planning: [bold]{result.pdf}[/] ({result.pages} pages)")
            return
    if as_json:
        typer.echo(json.dumps(summary, indent=2))
        return
    c, u = summary["campaign"], summary["unit"]
    console.print(f"[bold]{c['title']}[/] - {c['plant']}, {c['unit']}")
    console.print(f"{c['days']} day(s) of {c['hours_per_day']:g} h from {c['start_date']}, "
                  f"engineer {c['engineer']}")
    prep = Table(title="Preparation data", show_header=False)
    for key, label in [
        ("rated_mva", "Generator rated MVA"),
        ("rated_turbine_power_mw", "Rated turbine power [MW]"),
        ("rated_net_head_m", "Rated net head [m]"),
        ("rated_flow_m3s", "Rated flow [m3/s]"),
        ("rated_efficiency_pu", "Rated efficiency [pu]"),
        ("gross_head_m", "Gross head [m]"),
        ("head_loss_at_rated_flow_m", "Head loss at rated flow [m]"),
        ("water_starting_time_s", "Water starting time [s]"),
        ("inertia_constant_s", "Inertia constant H [s on MVA]"),
        ("characteristics", "Characteristics"),
    ]:
        value = u[key]
        text = f"{value:.4g}" if isinstance(value, float) else str(value)
        if key == "water_starting_time_s":
            text += f" ({u['water_starting_time_source']})"
        prep.add_row(escape(label), text)
    console.print(prep)
    table = Table(title="Tests and initial conditions (stroke: as planned / from the model)")
    for col in ("#", "title", "mode", "feedback", "disturbance", "P0 MW", "gross m",
                "planned %", "model %", "s"):
        left = col in ("title", "mode", "feedback", "disturbance")
        table.add_column(col, justify="left" if left else "right", no_wrap=not left,
                         max_width=24 if col == "title" else None, overflow="ellipsis")
    for t in summary["tests"]:
        planned = t["stroke_pct_planned"]
        table.add_row(
            str(t["number"]), t["title"], t["mode"].replace("_loop", ""), t["feedback"],
            t["disturbance"].replace("_", " ") + (" + PSS" if t["pss"] else ""),
            f"{t['power_mw']:.1f}", f"{t['gross_head_m']:.1f}",
            "-" if planned is None else f"{planned:.1f}", f"{t['stroke_pct_computed']:.1f}",
            f"{t['duration_s']:g}",
        )
    console.print(table)


@app.command("run")
def run_cmd(
    plan: Path = typer.Argument(..., help="The plan's YAML file."),
    source: str = typer.Option(
        "sim", help="Where the traces come from: 'sim' (the simulator) or 'bench' (the "
        "recordings the plan's tests declare; tests without one are skipped)."),
    out: Path | None = typer.Option(None, help="Run folder to create (must not exist)."),
    tests: str | None = typer.Option(None, help="Test numbers to run, e.g. 1,4 (all if absent)."),
    as_json: bool = typer.Option(False, "--json", help="Print the run's summary as JSON."),
):
    """Run a plan's tests, analyse them, judge the anticipated results, write the run folder."""
    from .runner import run_plan

    with _user_errors(), _progress() as bar:
        task = bar.add_task("Simulating", total=None)

        def tick(done, total, label):
            bar.update(task, completed=done, total=total, description=label)

        summary = run_plan(plan, out=out, source=source, tests=_parse_tests(tests), progress=tick)
    _render_run(summary, as_json)


VERDICT_STYLE = {"pass": "green", "fail": "bold red", "not computed": "yellow",
                 "not judged": "dim"}


def _render_run(summary, as_json: bool) -> None:
    from .report.formatting import fmt_expected, fmt_value

    results = {n: a.to_dict() for n, a in summary.analyses.items()}
    if as_json:
        typer.echo(json.dumps({"folder": str(summary.folder), "tests": results,
                               "skipped": summary.skipped}, indent=1))
        return
    table = Table(title="Anticipated and actual results")
    for col, just in (("#", "right"), ("anticipated", "left"), ("metric", "left"),
                      ("expected", "right"), ("actual", "right"), ("verdict", "left")):
        table.add_column(col, justify=just, overflow="fold")
    counts = {}
    for number, res in results.items():
        for e in res["expectations"]:
            counts[e["verdict"]] = counts.get(e["verdict"], 0) + 1
            metric = "" if e.get("metric") is None else f"{e['metric']}({e.get('signal') or ''})"
            style = VERDICT_STYLE.get(e["verdict"], "")
            table.add_row(str(number), escape(e.get("text") or ""), metric, fmt_expected(e),
                          fmt_value(e.get("actual")), f"[{style}]{e['verdict']}[/]")
    console.print(table)
    tally = ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
    console.print(f"{len(results)} tests, {tally}")
    if summary.skipped:
        console.print(f"Skipped (no recording): #{', #'.join(map(str, summary.skipped))}")
    console.print(f"Run folder: [bold]{summary.folder}[/]")


@app.command("validate")
def validate_cmd(
    run_dir: Path = typer.Argument(..., help="A bench run folder (campaign run --source bench)."),
    tests: str | None = typer.Option(None, help="Test numbers to use, e.g. 1,2,3,4 (all if absent)."),
    write_plan: Path | None = typer.Option(None, "--write-plan",
                                           help="Write the plan with the fitted extensions here."),
    as_json: bool = typer.Option(False, "--json", help="Print validation.json."),
):
    """Replay a bench run on the plan's model, name what it gets wrong, extend and calibrate it."""
    from .validation.validate import validate_run

    with _user_errors(), _progress() as bar:
        task = bar.add_task("Diagnosing", total=None)

        def tick(done, total, label):
            bar.update(task, completed=done, total=total, description=label)

        result = validate_run(run_dir, tests=_parse_tests(tests), write_plan=write_plan,
                              progress=tick)
    if as_json:
        typer.echo(json.dumps(result, indent=1))
        return
    style = {"extended": "bold green", "adequate": "green", "unexplained": "bold yellow"}
    console.print(f"Verdict: [{style.get(result['verdict'], '')}]{result['verdict']}[/]")
    for line in result["findings"]:
        console.print(f"- {escape(line)}")
    for w in result["warnings"]:
        console.print(f"[yellow]warning:[/] {escape(w)}")
    table = Table(title="NRMSE per test and signal: plan's model -> extended model")
    for col in ("#", "signal", "plan", "extended", "gain"):
        table.add_column(col, justify="right")
    for n, sigs in result["nrmse"].items():
        for sig, v in sigs.items():
            table.add_row(n, sig, f"{100 * v['baseline']:.2f} %", f"{100 * v['extended']:.2f} %",
                          f"{100 * (v['baseline'] - v['extended']):+.2f} %")
    console.print(table)
    rank = Table(title="Hypotheses tried")
    for col in ("round", "hypothesis", "delta BIC", "residual removed", "cross-validation",
                "kept", "parameters"):
        rank.add_column(col, justify="left" if col in ("hypothesis", "parameters") else "right")
    for r in result["ranking"]:
        params = ", ".join(f"{k}={v:.4g}" for k, v in r["parameters"].items())
        rank.add_row(str(r["round"]), r["name"], f"{r['delta_bic']:.0f}",
                     f"{100 * r['residual_share_removed']:.0f} %", r["cross_validation"],
                     "yes" if r["kept"] else "", params)
    console.print(rank)
    console.print(f"Written: {run_dir / 'validation.json'}"
                  + (f", {write_plan}" if write_plan else ""))


@app.command("report")
def report_cmd(
    run_dir: Path = typer.Argument(..., help="A run folder (campaign run)."),
    out: Path | None = typer.Option(None, help="The PDF to write (RUN_DIR/report.pdf if absent)."),
    templates: Path | None = typer.Option(None, help="A folder of templates and stylesheets in "
                                          "front of the defaults."),
    html: bool = typer.Option(False, "--html", help="Keep the intermediate HTML beside the PDF."),
):
    """Render a run into its PDF report (and write the discussion file once)."""
    from .report import render_report

    with _user_errors(), _progress() as bar:
        task = bar.add_task("Figures", total=None)

        def tick(done, total, label):
            bar.update(task, completed=done, total=total, description=label)

        result = render_report(run_dir, out_pdf=out, templates_dir=templates, keep_html=html,
                               progress=tick)
    console.print(f"Report: [bold]{result.pdf}[/] ({result.pages} pages, {result.figures} "
                  f"figures, {result.seconds:.1f} s)")
    console.print(f"Discussion: {result.discussion} (edit it and render again)")
    if result.html:
        console.print(f"HTML: {result.html}")


def example_plan() -> Path:
    """The bundled example plan (the methodology's example unit)."""
    from .report.demo import example_plan as bundled

    return bundled()


@app.command("demo")
def demo_cmd(
    out: Path | None = typer.Option(None, help="Folder to create for the demo (must not "
                                    "exist); runs/demo-<time> if absent."),
):
    """Run the bundled example on the simulator and its bench recordings; render both reports."""
    from .report.demo import run_demo

    console.print(f"Example plan: {example_plan()}")
    with _user_errors(), _progress() as bar:
        task = bar.add_task("Demo", total=None)

        def tick(stage, done, total, label):
            bar.update(task, completed=done, total=total, description=f"{stage}: {label}")

        demo = run_demo(out, progress=tick, plan=example_plan())
    for source, summary in demo.runs.items():
        console.rule(f"{'Simulated' if source == 'sim' else 'Bench'} run")
        _render_run(summary, as_json=False)
    for source, rep in demo.reports.items():
        console.print(f"{'Simulation' if source == 'sim' else 'Bench'} report: "
                      f"[bold]{rep.pdf}[/] ({rep.pages} pages)")


def main() -> None:  # pragma: no cover
    app()
