"""``campaign plan``: a plan's preparation data, its tests and their initial conditions, or
its daily planning printout."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.console import Console
from rich.text import Text

from ..errors import CampaignError, SimulationError
from ..procedures import PROCEDURES, procedure
from .outcome import _outcome
from .output import (
    Col,
    _bullets,
    _emit_json,
    _plural,
    _print,
    _report_json,
    console,
    fit_table,
)
from .progress import ProgressLine

DISTURBANCE_LABELS = {p.kind: p.label for p in PROCEDURES}
"""Each kind of disturbance in a few characters (its procedure's label)."""


def amplitude_text(disturbance) -> str:
    """A disturbance's size in a few characters: ``-0.005 pu``, ``+0.001 pu/s``, ``±0.005 pu``
    (its procedure's)."""
    return procedure(disturbance).amplitude(disturbance)


def plan_summary(plan_path: Path) -> dict:
    """Validate a plan and compute what the summary shows (used by ``campaign plan``).

    ``warnings`` (and each test's ``stroke_warning``): the tests whose planned initial stroke
    is more than :data:`campaign.report.strokes.STROKE_TOLERANCE_PCT` points from the
    model's (:func:`campaign.report.strokes.stroke_check`), warnings and not errors.
    """
    from ..plan import load_plan
    from ..report.planning import plan_days
    from ..report.strokes import planned_power_mw, stroke_check
    from ..simulator import initial_conditions

    plan = load_plan(plan_path)
    u = plan.unit
    planned = {p.test.number: (d.number, i + 1) for d in plan_days(plan)
               for i, p in enumerate(d.tests)}
    tests, warnings = [], []
    for t in plan.tests:
        try:
            ic, _ = initial_conditions(plan, t)
        except SimulationError as exc:
            raise SimulationError(f"{plan_path}: {exc}") from None
        warning = stroke_check(t.number, ic.stroke_pct_planned, ic.stroke_pct,
                               planned_power_mw(t, ic), ic.gross_head_m)
        if warning is not None:
            warnings.append(warning.text)
        tests.append({
            "number": t.number,
            "title": t.title,
            "mode": t.mode,
            "feedback": t.feedback or plan.governor.feedback,
            "disturbance": t.disturbance.kind,
            "disturbance_parameters": t.disturbance.model_dump(mode="json"),
            "amplitude": amplitude_text(t.disturbance),
            "day": t.day,
            "planned_day": planned[t.number][0],
            "planned_place": planned[t.number][1],
            "duration_s": t.duration_s,
            "power_mw": ic.power_mw,
            "gross_head_m": ic.gross_head_m,
            "stroke_pct_planned": ic.stroke_pct_planned,
            "stroke_pct_computed": ic.stroke_pct,
            "stroke_warning": None if warning is None else warning.text,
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
        "warnings": warnings,
    }


PREPARATION_ROWS = [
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
]


def render_plan(summary: dict, out: Console) -> None:
    """The plan's summary: campaign, preparation data, the tests table in the planning's
    order (:func:`campaign.report.planning.plan_days`), the stroke warnings."""
    c, u = summary["campaign"], summary["unit"]
    tests = sorted(summary["tests"], key=lambda t: (t["planned_day"], t["planned_place"]))
    _print(out, (str(c["title"]), "bold"), f" - {c['plant']}, {c['unit']}")
    _print(out, f"{_plural(c['days'], 'day')} of {c['hours_per_day']:g} h from "
                f"{c['start_date']}, engineer {c['engineer']}")
    values = []
    for key, _ in PREPARATION_ROWS:
        v = u[key]
        text = f"{v:.4g}" if isinstance(v, float) else str(v)
        if key == "water_starting_time_s":
            text += f" ({u['water_starting_time_source']})"
        values.append(text)
    prep = fit_table("Preparation data", [[
        Col("", [label for _, label in PREPARATION_ROWS], wrap=True, cap=None),
        Col("", values, wrap=True),
    ]], out.width)
    prep.show_header = False
    out.print(prep)

    def stroke(t):
        planned = t["stroke_pct_planned"]
        text = f"{'-' if planned is None else f'{planned:.1f}'}/{t['stroke_pct_computed']:.1f}"
        return Text(text + "!", style="yellow") if t["stroke_warning"] else text

    columns = [
        Col("#", [str(t["number"]) for t in tests], justify="right"),
        Col("day", [str(t["planned_day"]) for t in tests], justify="right"),
        Col("title", [t["title"] for t in tests], wrap=True, cap=20),
        Col("mode", [t["mode"].replace("_loop", "") for t in tests], drop=6),
        Col("feedback", [t["feedback"] for t in tests], drop=4),
        Col("disturbance", [DISTURBANCE_LABELS.get(t["disturbance"], t["disturbance"])
                            + (" + PSS" if t["pss"] else "") for t in tests], wrap=True),
        Col("amplitude", [t["amplitude"] for t in tests], justify="right"),
        Col("P0 MW", [f"{t['power_mw']:.1f}" for t in tests], justify="right", drop=2),
        Col("gross m", [f"{t['gross_head_m']:.1f}" for t in tests], justify="right", drop=7),
        Col("stroke %", [stroke(t) for t in tests], justify="right", drop=3),
        Col("s", [f"{t['duration_s']:g}" for t in tests], justify="right", drop=5),
    ]
    out.print(fit_table("Tests, their day and initial conditions (in order; stroke: "
                        "planned/model)", [columns], out.width))
    _bullets(out, Text("warning:", style="yellow"), summary["warnings"])


def plan_cmd(
    plan: Path = typer.Argument(..., metavar="PLAN", help="The plan's YAML file."),
    as_json: bool = typer.Option(False, "--json", help="Print the summary (with --print: "
                                 "the printout's file and pages) as JSON."),
    print_: bool = typer.Option(False, "--print", help="Write the daily planning printout "
                                "(PDF): one page per test day."),
    out: Path | None = typer.Argument(None, metavar="PDF", help="With --print: the PDF to "
                                      "write (PLAN's name with -planning.pdf if absent)."),
    templates: Path | None = typer.Option(None, metavar="DIR", help="A folder of templates "
                                          "in front of the defaults (with --print)."),
    html: bool = typer.Option(False, "--html", help="Keep the intermediate HTML (with --print)."),
):
    """Validate a plan and print its preparation data, tests and computed initial conditions."""
    with _outcome():
        if print_:
            from ..report import render_planning
            from ..report.planning import default_planning_pdf

            with ProgressLine("Writing the planning"):
                plan_summary(plan)  # the plan must load and every test must be reachable
                target = out or default_planning_pdf(plan)
                if target.exists():
                    raise CampaignError(f"{target}: exists already; not overwritten (give "
                                        "another file name)")
                result = render_planning(plan, target, templates_dir=templates,
                                         keep_html=html)
            if as_json:
                _emit_json(_report_json(result))
            else:
                _print(console, "Planning: ", (str(result.pdf), "bold"),
                       f" ({_plural(result.pages, 'page')})")
                _bullets(console, Text("warning:", style="yellow"), list(result.warnings))
            return
        summary = plan_summary(plan)
        if as_json:  # its numbers as a results file writes them (no float noise)
            from ..results_io import rounded

            typer.echo(json.dumps(rounded(summary), indent=2))
        else:
            render_plan(summary, console)
