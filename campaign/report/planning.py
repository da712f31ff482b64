"""The daily planning printout of a plan (methodology, section 3: "make a daily planning").

One page per test day from ``campaign.start_date`` (consecutive days), ``campaign.days`` of
``campaign.hours_per_day`` hours, after a first page with the planning's rules, the stroke
warnings and the preparation data still missing. Each test's estimated duration is its
record length (``duration_s``), plus a settling margin (:data:`SETTLING_MARGIN_MIN`: the
unit back to a steady state and the record checked), plus its set-up time (``setup_min``). A
day planned over its hours is flagged on its page.

The order follows the methodology's own rules (:data:`~.planning_order.RULES`, printed on the
first page), given and applied in :mod:`campaign.report.planning_order`. Each test's planned
initial stroke is checked against the model's steady-state stroke at its power and head
(:mod:`campaign.report.strokes`): more than :data:`~.strokes.STROKE_TOLERANCE_PCT` percentage
points apart is a warning, on the printout and in ``campaign plan``.
"""

from __future__ import annotations

import datetime as _dt
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..procedures import PROCEDURES
from .errors import ReportError
from .planning_order import RULES, governor_changes, head_changes, head_m, order_tests
from .strokes import STROKE_TOLERANCE_PCT, model_strokes, stroke_warnings

SETTLING_MARGIN_MIN = 5.0
"""Margin after each record [min]: the unit settles back, the record is checked. The plan has
no key for it."""

OPEN_LOOP_PANEL = {p.kind: p.panel for p in PROCEDURES if p.kind != "load_step"}
"""The open-loop disturbance's name on the controller panel (its procedure's)."""

_SETTING_FIELDS = (
    ("kp", "Kp", "{}"),
    ("ki_per_s", "Ki", "{} /s"),
    ("kd_s", "Kd", "{} s"),
    ("derivative_filter_s", "Td", "{} s"),
)


# ----------------------------------------------------------------- the days


@dataclass
class PlannedTest:
    """A test on a day, with its estimated duration [min] and its place in the day."""

    test: object
    record_min: float
    settling_min: float
    setup_min: float
    start_min: float = 0.0
    fixed_day: bool = False

    @property
    def total_min(self) -> float:
        return self.record_min + self.settling_min + self.setup_min

    @property
    def end_min(self) -> float:
        return self.start_min + self.total_min


@dataclass
class Day:
    """One test day."""

    number: int
    date: _dt.date
    hours: float
    tests: list[PlannedTest] = field(default_factory=list)

    @property
    def total_min(self) -> float:
        return sum(p.total_min for p in self.tests)

    @property
    def capacity_min(self) -> float:
        return 60.0 * self.hours

    @property
    def over_min(self) -> float:
        return max(0.0, self.total_min - self.capacity_min)

    @property
    def over(self) -> bool:
        return self.total_min > self.capacity_min + 1e-9


def estimate(test, settling_min: float = SETTLING_MARGIN_MIN) -> PlannedTest:
    """A test's estimated duration: record + settling margin + set-up [min]."""
    return PlannedTest(test, test.duration_s / 60.0, settling_min, test.setup_min)


def plan_days(plan, settling_min: float = SETTLING_MARGIN_MIN) -> list[Day]:
    """Place the plan's tests on its days and order each day (rules of
    :mod:`campaign.report.planning_order`): the tests with a day on it, the others in
    :func:`~.planning_order.order_tests`' order each into the first day with room (else the
    day with the most room left, flagged over its hours), then each day in
    :func:`~.planning_order.order_tests`' order, timed from 0:00."""
    c = plan.campaign
    days = [Day(i + 1, c.start_date + _dt.timedelta(days=i), c.hours_per_day)
            for i in range(c.days)]
    for t in plan.tests:
        if t.day is not None:
            p = estimate(t, settling_min)
            p.fixed_day = True
            days[t.day - 1].tests.append(p)
    for t in order_tests(plan, [t for t in plan.tests if t.day is None]):
        p = estimate(t, settling_min)
        target = next((d for d in days if d.total_min + p.total_min <= d.capacity_min + 1e-9),
                      None)
        if target is None:  # no day has room: the one with the most left, flagged over
            target = max(days, key=lambda d: d.capacity_min - d.total_min)
        target.tests.append(p)
    for d in days:
        by_number = {p.test.number: p for p in d.tests}
        d.tests = [by_number[t.number] for t in order_tests(plan, [p.test for p in d.tests])]
        clock = 0.0
        for p in d.tests:
            p.start_min = clock
            clock += p.total_min
    return days


# ----------------------------------------------------------------- the printout's context


def _hm(minutes: float) -> str:
    m = int(round(minutes))
    return f"{m // 60}:{m % 60:02d}"


def _num(x: float, digits: int = 4) -> str:
    """A setting as an engineer writes it: ``2``, ``0.4``, ``0.005`` (no float noise)."""
    return f"{float(f'{x:.{digits}g}'):g}"


def panel_settings(plan, test) -> dict:
    """The controller-panel settings of a test (section 6.1's panel)."""
    d = test.disturbance
    closed = test.mode == "closed_loop"
    isl = plan.island
    return {
        "operating_mode": "Closed loop" if closed else "Opened loop",
        "closed_loop_disturbance": ("File" if d.kind == "file" else "Step") if closed else "Step",
        "open_loop_disturbance": "Step" if closed else OPEN_LOOP_PANEL.get(d.kind, d.kind),
        "delta_p0_mw": _num(test.panel.delta_p0_mw),
        "delta_f0_pu": _num(test.panel.delta_f0_pu),
        "frequency_limits": f"{_num(isl.freq_dev_min_pu)} / {isl.freq_dev_max_pu:+g} pu"
        if closed else "–",
        "pss": "on" if test.pss else "off",
    }


@dataclass(frozen=True)
class Setting:
    """One governor setting to set for a test: its name, its value in words, and whether
    the test changes it from the plan's governor (or, for the PSS, switches it on)."""

    name: str
    value: str
    changed: bool


def governor_settings(plan, test) -> list[Setting]:
    """The governor settings to set for a test: Kp, Ki, Kd, Td, the permanent droop R, the
    droop's feedback, the PSS emulation; the dead band and the derivative's input when not
    the defaults or changed. ``changed`` marks the test's own values (its ``governor:`` and
    ``feedback``, the PSS on)."""
    g = plan.governor.model_dump()
    changes = governor_changes(plan, test)
    value = {**g, **changes}
    out = [Setting(label, fmt.format(_num(value[key])), key in changes)
           for key, label, fmt in _SETTING_FIELDS]
    out.append(Setting("R", f"{_num(100 * value['permanent_droop_pu'])} %",
                       "permanent_droop_pu" in changes))
    if value["dead_band_pu"] or "dead_band_pu" in changes:
        out.append(Setting("dead band", f"±{_num(value['dead_band_pu'])} pu",
                           "dead_band_pu" in changes))
    if value["derivative_on"] != "error" or "derivative_on" in changes:
        out.append(Setting("derivative on", str(value["derivative_on"]),
                           "derivative_on" in changes))
    out.append(Setting("feedback", str(value["feedback"]), "feedback" in changes))
    out.append(Setting("PSS", "on" if test.pss else "off", bool(test.pss)))
    return out


RECORD_COLUMNS: tuple[str, ...] = ("P0 [MW]", "Stroke [%]", "Gross head [m]", "File name",
                                   "Time", "Initials")
"""The printout's blank columns, filled in by hand during the test: what was recorded."""


def planning_context(plan) -> dict:
    """The planning template's context."""
    from .chapters.words import disturbance_text
    from .preparation import checklist

    u = plan.unit
    initial = model_strokes(plan)
    warnings = stroke_warnings(plan, initial)
    warned = {w.test: w for w in warnings}
    days = []
    for d in plan_days(plan):
        rows = []
        previous_head = None
        for p in d.tests:
            t = p.test
            op, ic = t.operating_point, initial[t.number]
            head = head_m(plan, t)
            point = []
            if op.power_mw is not None:
                point.append(f"P0 = {op.power_mw:g} MW ({100 * op.power_mw / u.rated_mva:.0f} % "
                             "of rated MVA)")
            if op.stroke_pct is not None:
                point.append(f"stroke {op.stroke_pct:g} %, model {ic.stroke_pct:.1f} %")
            else:
                point.append(f"stroke (model) {ic.stroke_pct:.1f} %")
            point.append(f"gross head {head:g} m")
            w = warned.get(t.number)
            rows.append({
                "number": t.number, "title": t.title,
                "head_m": f"{head:g}",
                "new_head": previous_head is None or round(head, 3) != round(previous_head, 3),
                "start": _hm(p.start_min), "end": _hm(p.end_min),
                "operating_point": point,
                "stroke_warning": w.short if w else None,
                "mode": "open loop" if t.mode == "open_loop" else "closed loop",
                "disturbance": disturbance_text(t, plan),
                "panel": panel_settings(plan, t),
                "settings": governor_settings(plan, t),
                "record_min": _num(p.record_min, 3), "settling_min": _num(p.settling_min, 3),
                "setup_min": _num(p.setup_min, 3), "total": _hm(p.total_min),
                "total_min": f"{p.total_min:.0f}",
                "fixed_day": p.fixed_day,
            })
            previous_head = head
        tests = [p.test for p in d.tests]
        heads = []
        for t in tests:
            h = f"{head_m(plan, t):g}"
            if not heads or heads[-1][0] != h:
                heads.append((h, []))
            heads[-1][1].append(t.number)
        days.append({
            "number": d.number, "date": d.date.isoformat(),
            "weekday": d.date.strftime("%A"), "hours": d.hours, "tests": rows,
            "total": _hm(d.total_min), "capacity": _hm(d.capacity_min),
            "over": d.over, "over_by": _hm(d.over_min),
            "left": _hm(max(0.0, d.capacity_min - d.total_min)),
            "heads": heads, "head_changes": head_changes(plan, tests),
        })
    items = checklist(plan)
    return {
        "campaign": plan.campaign, "plan": plan, "days": days,
        "missing": [i for i in items if i.flagged],
        "rules": RULES,
        "stroke_warnings": [w.text for w in warnings],
        "stroke_tolerance_pct": STROKE_TOLERANCE_PCT,
        "record_columns": RECORD_COLUMNS,
        "settling_min": SETTLING_MARGIN_MIN,
        "today": _dt.date.today().isoformat(),
    }
def render_planning(plan_path, out_pdf, templates_dir=None, keep_html: bool = False):
    """Render the daily planning of a plan into a PDF (one page per day).

    Parameters
    ----------
    plan_path : path
        The plan's YAML file.
    out_pdf : path
        The PDF to write.
    templates_dir : path, optional
        A folder whose ``planning.html.j2`` / ``planning.css`` (or ``custom.css``) replace
        the defaults.
    keep_html : bool
        Keep the intermediate HTML beside the PDF.

    Returns
    -------
    ReportOutput
        With the stroke warnings (:func:`~.strokes.stroke_warnings`' texts) as its ``warnings``.

    Raises
    ------
    ReportError
        A bad templates folder, a template error, an unwritable output; PlanError for a bad
        plan.
    """
    from ..plan import load_plan
    from .render import (
        LocalFetcher,
        ReportOutput,
        _styles,
        _with_styles,
        environment,
        render_template,
        search_path,
        write_pdf,
    )

    t0 = time.perf_counter()
    plan = load_plan(plan_path)
    out_pdf = Path(out_pdf)
    if out_pdf.is_dir() or not out_pdf.parent.is_dir():
        raise ReportError(f"{out_pdf}: expected a PDF file name in an existing folder")
    dirs = search_path(templates_dir)
    env = environment(dirs)
    context = planning_context(plan)
    html = render_template(env, "planning.html.j2", context)
    css = _styles(env, "planning.css")
    html_path = None
    if keep_html:
        html_path = out_pdf.with_suffix(".html")
        html_path.write_text(_with_styles(html, css), encoding="utf-8")
    tmp = Path(tempfile.mkdtemp(prefix="campaign-planning-"))
    try:
        pages = write_pdf(html, tmp, out_pdf, css, None,
                          LocalFetcher([Path(plan_path).resolve().parent, *dirs]))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return ReportOutput(out_pdf, html_path, None, pages, 0, time.perf_counter() - t0,
                        list(context["stroke_warnings"]))


def default_planning_pdf(plan_path) -> Path:
    """Where ``campaign plan PLAN --print`` writes without a file name: ``<plan>-planning.pdf``
    beside the plan."""
    p = Path(plan_path)
    return p.with_name(f"{p.stem}-planning.pdf")
