"""The daily planning printout of a plan (methodology, section 3: "make a daily planning").

One page per test day from ``campaign.start_date`` (consecutive days), ``campaign.days`` of
``campaign.hours_per_day`` hours. Tests with a ``day`` go to that day; the others are placed
in the plan's order into the first day with room left. Each test's estimated duration is its
record length (``duration_s``), plus a settling margin (:data:`SETTLING_MARGIN_MIN`: the
unit back to a steady state and the record checked), plus its set-up time (``setup_min``). A
day planned over its hours is flagged on its page. The first page lists the preparation data
still missing (the checklist of :mod:`campaign.report.preparation`).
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

SETTLING_MARGIN_MIN = 5.0
"""Margin after each record [min]: the unit settles back, the record is checked. The plan has
no key for it."""

OPEN_LOOP_PANEL = {p.kind: p.panel for p in PROCEDURES if p.kind != "load_step"}
"""The open-loop disturbance's name on the controller panel (its procedure's)."""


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
    """Place the plan's tests on its days (see the module's docstring)."""
    c = plan.campaign
    days = [Day(i + 1, c.start_date + _dt.timedelta(days=i), c.hours_per_day)
            for i in range(c.days)]
    order = {t.number: i for i, t in enumerate(plan.tests)}
    for t in plan.tests:
        if t.day is not None:
            p = estimate(t, settling_min)
            p.fixed_day = True
            days[t.day - 1].tests.append(p)
    for t in plan.tests:
        if t.day is not None:
            continue
        p = estimate(t, settling_min)
        target = next((d for d in days if d.total_min + p.total_min <= d.capacity_min + 1e-9),
                      None)
        if target is None:  # no day has room: the one with the most left, flagged over
            target = max(days, key=lambda d: d.capacity_min - d.total_min)
        target.tests.append(p)
    for d in days:
        d.tests.sort(key=lambda p: order[p.test.number])
        clock = 0.0
        for p in d.tests:
            p.start_min = clock
            clock += p.total_min
    return days


def _hm(minutes: float) -> str:
    m = int(round(minutes))
    return f"{m // 60}:{m % 60:02d}"


def panel_settings(plan, test) -> dict:
    """The controller-panel settings of a test (section 6.1's panel)."""
    d = test.disturbance
    closed = test.mode == "closed_loop"
    isl = plan.island
    return {
        "operating_mode": "Closed loop" if closed else "Opened loop",
        "closed_loop_disturbance": ("File" if d.kind == "file" else "Step") if closed else "Step",
        "open_loop_disturbance": "Step" if closed else OPEN_LOOP_PANEL.get(d.kind, d.kind),
        "delta_p0_mw": f"{test.panel.delta_p0_mw:g}",
        "delta_f0_pu": f"{test.panel.delta_f0_pu:g}",
        "frequency_limits": f"{isl.freq_dev_min_pu:g} / {isl.freq_dev_max_pu:+g} pu"
        if closed else "–",
        "pss": "on" if test.pss else "off",
    }


def planning_context(plan) -> dict:
    """The planning template's context."""
    from .chapters.words import disturbance_text
    from .preparation import checklist

    u = plan.unit
    days = []
    for d in plan_days(plan):
        rows = []
        for p in d.tests:
            t = p.test
            op = t.operating_point
            point = []
            if op.power_mw is not None:
                point.append(f"P0 = {op.power_mw:g} MW ({100 * op.power_mw / u.rated_mva:.0f} % "
                             "of rated MVA)")
            if op.stroke_pct is not None:
                point.append(f"stroke {op.stroke_pct:g} %")
            point.append(f"gross head {op.gross_head_m or u.gross_head_m:g} m")
            changes = {}
            if t.governor is not None:
                changes = {k: v for k, v in t.governor.model_dump().items() if v is not None}
            rows.append({
                "number": t.number, "title": t.title,
                "start": _hm(p.start_min), "end": _hm(p.end_min),
                "operating_point": ", ".join(point),
                "mode": "open loop" if t.mode == "open_loop" else "closed loop",
                "feedback": t.feedback or plan.governor.feedback,
                "disturbance": disturbance_text(t, plan),
                "panel": panel_settings(plan, t),
                "gains": ", ".join(f"{k} = {v:g}" for k, v in changes.items()),
                "record_min": f"{p.record_min:.1f}", "settling_min": f"{p.settling_min:g}",
                "setup_min": f"{p.setup_min:g}", "total": _hm(p.total_min),
                "fixed_day": p.fixed_day,
            })
        days.append({
            "number": d.number, "date": d.date.isoformat(),
            "weekday": d.date.strftime("%A"), "hours": d.hours, "tests": rows,
            "total": _hm(d.total_min), "capacity": _hm(d.capacity_min),
            "over": d.over, "over_by": _hm(d.over_min), "left": _hm(max(0.0, d.capacity_min - d.total_min)),
        })
    items = checklist(plan)
    return {
        "campaign": plan.campaign, "plan": plan, "days": days,
        "missing": [i for i in items if i.flagged],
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
    html = render_template(env, "planning.html.j2", planning_context(plan))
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
    return ReportOutput(out_pdf, html_path, None, pages, 0, time.perf_counter() - t0)


def default_planning_pdf(plan_path) -> Path:
    """Where ``campaign plan PLAN --print`` writes without a file name: ``<plan>-planning.pdf``
    beside the plan."""
    p = Path(plan_path)
    return p.with_name(f"{p.stem}-planning.pdf")
