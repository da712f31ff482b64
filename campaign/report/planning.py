"""The daily planning printout of a plan (methodology, section 3: "make a daily planning").

One page per test day from ``campaign.start_date`` (consecutive days), ``campaign.days`` of
``campaign.hours_per_day`` hours, after a first page with the planning's rules, the stroke
warnings and the preparation data still missing. Each test's estimated duration is its
record length (``duration_s``), plus a settling margin (:data:`SETTLING_MARGIN_MIN`: the
unit back to a steady state and the record checked), plus its set-up time (``setup_min``). A
day planned over its hours is flagged on its page.

The order follows the methodology's own rules (:data:`RULES`, printed on the first page):

1. A test with a ``day`` stays on that day; the others fill the days in the order below, each
   into the first day with room left.
2. Tests at one gross head together: the reservoir level is not a bench setting, so a day
   changes head as few times as possible. The plan's gross head (``unit.gross_head_m``, the
   level expected) first, then the other heads, the nearest to it first (a reservoir's level
   moves gradually), the lower of two as near.
3. At one head, the methodology's sequence (:data:`SEQUENCE`): the open-loop frequency
   steps, frequency ramps, gate-control ramps, the frequency sweep and the sinus (6.3), then
   the closed-loop load steps (6.4), the tests with the PSS emulation last (6.5).
4. Of one kind, the tests at the plan's governor settings first, then each other set of
   settings (feedback, gains) together ("repeat similar tests varying the controller
   gains").
5. Small to large amplitude ("start with small amplitude frequency steps and increase
   amplitudes progressively"; 6.4 likewise for the load steps), by absolute size (a step's
   amplitude, a ramp's excursion, a sweep's or sinus' crest): a +/- pair of one size
   together, the negative first ("negative and positive tests").
6. Ties by the initial power, then by the test's number: the YAML's order never matters.

Each test's planned initial stroke is checked against the model's steady-state stroke at its
power and head (:func:`stroke_check`): more than :data:`STROKE_TOLERANCE_PCT` percentage
points apart is a warning, on the printout and in ``campaign plan``.
"""

from __future__ import annotations

import datetime as _dt
import math
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..procedures import BY_KIND, PROCEDURES
from .errors import ReportError

SETTLING_MARGIN_MIN = 5.0
"""Margin after each record [min]: the unit settles back, the record is checked. The plan has
no key for it."""

STROKE_TOLERANCE_PCT = 3.0
"""Largest difference between a test's planned initial stroke and the model's steady-state
stroke at its power and head [percentage points of stroke] before a warning. A few points:
the example's planned strokes are within 1.5 points of the model where the plan's head is
the methodology's; 7.6 points (76 % planned, 68.4 % from the model at 66 m) is a wrong
calibration, characteristic or head, to be found before the test, not after it."""

OPEN_LOOP_PANEL = {p.kind: p.panel for p in PROCEDURES if p.kind != "load_step"}
"""The open-loop disturbance's name on the controller panel (its procedure's)."""

SEQUENCE: tuple[str, ...] = (
    "frequency_step", "frequency_ramp", "gate_ramp", "frequency_sweep", "sinus",
    "file:frequency", "file:gate", "load_step", "file:load",
)
"""The methodology's sequence of disturbances at one head (sections 6.3 and 6.4): frequency
steps, frequency ramps, gate-control ramps, the sweep, the sinus, then the closed-loop load
steps; a file's signal after the kinds of what it drives. A kind not listed comes after, in
the registry's order (:data:`campaign.procedures.PROCEDURES`)."""

RULES: tuple[str, ...] = (
    "A test with a day in the plan stays on that day; the others fill the first day with "
    "room, taken in the order below.",
    "Tests at one gross head together (the reservoir level is not a bench setting): the "
    "plan's gross head first, then the other heads, the nearest first.",
    "At one head, the methodology's sequence: frequency steps, frequency ramps, gate-control "
    "ramps, sweep, sinus (6.3), load steps (6.4), PSS emulation last (6.5).",
    "Of one kind, the plan's governor settings first, then each other set of settings "
    "(feedback, gains) together.",
    "Small to large amplitude (step, ramp excursion, crest), a +/- pair of one size "
    "together, negative first.",
    "Ties by initial power, then test number.",
)
"""The planning's rules, one line each, as the printout's first page gives them (see the
module's docstring)."""

_SETTING_FIELDS = (
    ("kp", "Kp", "{}"),
    ("ki_per_s", "Ki", "{} /s"),
    ("kd_s", "Kd", "{} s"),
    ("derivative_filter_s", "Td", "{} s"),
)


# ----------------------------------------------------------------- the order rules


def head_m(plan, test) -> float:
    """A test's gross head [m]: its operating point's, else the unit's."""
    return float(test.operating_point.gross_head_m or plan.unit.gross_head_m)


def disturbance_size(disturbance) -> float | None:
    """A disturbance's signed size, in its own unit: a step's amplitude [pu], a ramp's
    excursion (rate x duration) [pu], a sweep's or a sinus' crest [pu]; None for a file's
    signal (its size is the file's)."""
    d = disturbance
    if getattr(d, "amplitude_pu", None) is not None:
        return float(d.amplitude_pu)
    if getattr(d, "rate_pu_per_s", None) is not None:
        return float(d.rate_pu_per_s) * float(getattr(d, "ramp_duration_s", 1.0))
    if getattr(d, "crest_pu", None) is not None:
        return float(d.crest_pu)
    return None


def _stage(test) -> int:
    d = test.disturbance
    name = f"file:{d.target}" if d.kind == "file" else d.kind
    if name in SEQUENCE:
        return SEQUENCE.index(name)
    return len(SEQUENCE) + list(BY_KIND).index(d.kind)


def governor_changes(plan, test) -> dict:
    """The settings a test changes from the plan's governor: its ``governor:`` values that
    differ, and its ``feedback`` when it is not the governor's."""
    out = {}
    if test.governor is not None:
        base = plan.governor.model_dump()
        out = {k: v for k, v in test.governor.model_dump().items()
               if v is not None and v != base.get(k)}
    if test.feedback is not None and test.feedback != plan.governor.feedback:
        out["feedback"] = test.feedback
    return out


def order_key(plan, test) -> tuple:
    """A test's place at one head by rules 3-6 (see the module's docstring): PSS emulation,
    the methodology's sequence, the settings (the plan's first), the absolute size (a
    +/- pair of one size together, negative first), the initial power, the number."""
    changes = governor_changes(plan, test)
    settings = (1, ", ".join(f"{k}={v}" for k, v in sorted(changes.items()))) if changes \
        else (0, "")
    size = disturbance_size(test.disturbance)
    magnitude = math.inf if size is None else round(abs(size), 12)
    sign = 0 if size is None or size < 0 else 1
    power = test.operating_point.power_mw
    return (int(test.pss), _stage(test), settings, magnitude, sign,
            math.inf if power is None else power, test.number)


def order_tests(plan, tests) -> list:
    """Tests in the planning's order (rules 2-6 of the module's docstring): grouped by gross
    head, the plan's gross head first, then the others by their distance from it (the lower
    of two as far), each group by :func:`order_key`. The same tests in any order give the
    same list.

    Parameters
    ----------
    plan : Plan
        The plan (its unit's gross head and governor).
    tests : iterable of Test
        The tests to order (a day's, or all of the plan's).

    Returns
    -------
    list of Test
    """
    h0 = round(float(plan.unit.gross_head_m), 3)
    groups: dict[float, list] = {}
    for t in sorted(tests, key=lambda t: order_key(plan, t)):
        groups.setdefault(round(head_m(plan, t), 3), []).append(t)
    heads = sorted(groups, key=lambda h: (abs(h - h0), h))
    return [t for h in heads for t in groups[h]]


def head_changes(plan, tests) -> int:
    """How many times the gross head changes along tests in their order."""
    heads = [round(head_m(plan, t), 3) for t in tests]
    return sum(a != b for a, b in zip(heads, heads[1:], strict=False))


# ----------------------------------------------------------------- the stroke check


@dataclass(frozen=True)
class StrokeWarning:
    """A test whose planned initial stroke and the model's differ by more than the tolerance.

    Attributes
    ----------
    test : int
        The test's number.
    planned_pct, model_pct : float
        The plan's initial stroke and the model's steady-state stroke at the test's power
        and head [%].
    power_mw, gross_head_m : float
        The operating point the model's stroke is for.
    tolerance_pct : float
        The accepted difference [percentage points].
    """

    test: int
    planned_pct: float
    model_pct: float
    power_mw: float
    gross_head_m: float
    tolerance_pct: float

    @property
    def difference_pct(self) -> float:
        """Planned minus model [percentage points]."""
        return self.planned_pct - self.model_pct

    @property
    def short(self) -> str:
        """The warning beside the test's row (which gives both strokes): what to do."""
        return (f"{abs(self.difference_pct):.1f} points from the model's: check the stroke "
                "calibration or the characteristic before the test")

    @property
    def text(self) -> str:
        """The warning in one sentence: the test, both strokes, what to do."""
        return (f"Test #{self.test}: planned initial stroke {self.planned_pct:.1f} %, model "
                f"{self.model_pct:.1f} % at {self.power_mw:g} MW and {self.gross_head_m:g} m "
                f"gross head ({abs(self.difference_pct):.1f} points apart, more than "
                f"{self.tolerance_pct:g}): check the stroke calibration or the turbine "
                "characteristic before the test")


def stroke_check(test: int, planned_pct: float | None, model_pct: float, power_mw: float,
                 gross_head_m: float, tolerance_pct: float = STROKE_TOLERANCE_PCT
                 ) -> StrokeWarning | None:
    """The warning of a test whose planned initial stroke is more than ``tolerance_pct``
    points from the model's, or None.

    Parameters
    ----------
    test : int
        The test's number.
    planned_pct : float or None
        The plan's initial stroke [%] (``operating_point.stroke_pct``); None: nothing to check.
    model_pct : float
        The model's steady-state stroke at the test's power and head [%]
        (:func:`campaign.model.steady_state.initial_conditions`).
    power_mw, gross_head_m : float
        The operating point [MW], [m], for the text.
    tolerance_pct : float
        The accepted difference [percentage points] (:data:`STROKE_TOLERANCE_PCT`).
    """
    if planned_pct is None or abs(planned_pct - model_pct) <= tolerance_pct:
        return None
    return StrokeWarning(test, float(planned_pct), float(model_pct), float(power_mw),
                         float(gross_head_m), float(tolerance_pct))


def model_strokes(plan) -> dict:
    """Each test's initial conditions from the model, by number
    (:func:`campaign.model.steady_state.initial_conditions`).

    Raises
    ------
    SimulationError
        An operating point the model cannot reach.
    """
    from ..model.steady_state import initial_conditions

    return {t.number: initial_conditions(plan, t)[0] for t in plan.tests}


def planned_power_mw(test, ic) -> float:
    """The test's P0 as the plan gives it (the model's when the plan gives a stroke only)."""
    power = test.operating_point.power_mw
    return ic.power_mw if power is None else power


def stroke_warnings(plan, initial=None) -> list[StrokeWarning]:
    """The stroke warnings of a plan's tests, in the plan's order (see :func:`stroke_check`);
    ``initial``: their initial conditions by number, if computed already."""
    initial = initial or model_strokes(plan)
    out = []
    for t in plan.tests:
        ic = initial[t.number]
        w = stroke_check(t.number, ic.stroke_pct_planned, ic.stroke_pct,
                         planned_power_mw(t, ic), ic.gross_head_m)
        if w is not None:
            out.append(w)
    return out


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
    """Place the plan's tests on its days and order each day (rules of the module's
    docstring): the tests with a day on it, the others in :func:`order_tests`' order each
    into the first day with room (else the day with the most room left, flagged over its
    hours), then each day in :func:`order_tests`' order, timed from 0:00."""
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
        With the stroke warnings (:func:`stroke_warnings`' texts) as its ``warnings``.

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
