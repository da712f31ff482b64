"""The tests chapter: one section per test of the run, in the plan's order.

Each section gives the test's description, its initial conditions (planned, the model's
steady state, recorded), the anticipated results, the actual results (the verdicts, the step
response table, the other figures computed on the record), the analysis' observations, the
engineer's discussion and the figures of its kind (:mod:`.test_figures`).
"""

from __future__ import annotations

from ...errors import CampaignError
from ..discussion import render_markdown
from ..formatting import DASH, fmt_actual, fmt_expected, fmt_fixed, fmt_value, row_scale
from .test_figures import figures_of_test
from .words import KIND_TEXT, SIGNAL_TEXT, disturbance_text

STEP_COLUMNS = [("initial", "initial", ""), ("final", "final", ""), ("change", "change", ""),
                ("dead_time_s", "dead time", "s"), ("rise_time_s", "rise 10-90 %", "s"),
                ("overshoot_pct", "overshoot", "%"),
                ("peak_deviation", "peak deviation", ""),
                ("peak_deviation_time_s", "at", "s"), ("settling_time_s", "settling", "s")]
"""The step table's columns: (figure, header, unit); the levels and the peak deviation are in
per unit of the signal's base."""

LEVELS = ("initial", "final", "change", "peak_deviation")
"""The step table's columns in the signal's unit, shown to the row's scale."""

NOT_SETTLED = "not settled"
"""The settling cell of a response not settled within the record."""


def step_cells(f) -> list[str]:
    """A step table's cells for one signal's :class:`~campaign.analysis.records.StepRecord`.

    The levels are shown to the scale of the signal's largest level or departure (no float
    noise); an excursion (the island frequency's dip) has its peak deviation and a dash for
    overshoot and rise time; a level response its overshoot, relative to the final change,
    and a dash for the peak deviation (its peak is in the overshoot); a response not settled
    within the record reads "not settled".
    """
    scale = row_scale(f.initial, f.final, f.change, f.peak_deviation)
    cells = []
    for key, _, _ in STEP_COLUMNS:
        value = getattr(f, key)
        if key in ("peak_deviation", "peak_deviation_time_s") and f.response != "excursion":
            cells.append(DASH)
        elif key == "settling_time_s" and value is None and f.settled is False:
            cells.append(NOT_SETTLED)
        elif key in LEVELS:
            cells.append(fmt_value(value, scale=scale))
        else:
            cells.append(fmt_value(value, digits=3))
    return cells


def tests_chapter(run, discussion, figures, curves) -> list[dict]:
    """The sections of the tests chapter, one per test of the run, their figures added to
    ``figures`` (a :class:`~.figure_list.FigureList`) in order."""
    plan = run.plan
    numbers = run.test_numbers
    out = []
    for n in numbers:
        test = plan.test(n)
        res = run.analysis(n)
        trace = run.trace(n)
        step_rows, rows = computed_rows(test, res)
        figs = figures_of_test(figures, run, test, res, trace, set(numbers), curves)
        md = discussion.tests.get(n)
        out.append({
            "number": n,
            "id": f"test-{n}",
            "title": test.title,
            "kind": test.disturbance.kind,
            "kind_text": KIND_TEXT.get(test.disturbance.kind, test.disturbance.kind),
            "mode": test.mode,
            "pss": test.pss,
            "description": description_rows(plan, test),
            "initial": initial_rows(plan, test, run.entry(n), res),
            "anticipated": anticipated(test),
            "expectations": expectation_rows(res),
            "step_columns": [(label, unit) for _, label, unit in STEP_COLUMNS],
            "step_rows": step_rows,
            "computed": rows,
            "observations": list(res.observations),
            "discussion": render_markdown(md) if md and md.strip() else None,
            "figures": figs,
            "day": test.day,
        })
    return out


def description_rows(plan, test) -> list[tuple[str, str]]:
    """The test's description: (label, text)."""
    u = plan.unit
    op = test.operating_point
    feedback = test.feedback or plan.governor.feedback
    fb_text = {"gate": "Gate feedback", "pid_output": "PID output feedback",
               "power": "Power feedback (permanent droop to power)"}[feedback]
    rows = [("Mode", "Open loop" if test.mode == "open_loop" else
             "Closed loop (island emulated by the bench)")]
    if op.power_mw is not None:
        rows.append(("Operating point", f"Power at {100 * op.power_mw / u.rated_mva:.0f} % of "
                                        f"rated MVA ({op.power_mw:g} MW)"))
    else:
        rows.append(("Operating point", f"Servomotor stroke {op.stroke_pct:g} %"))
    rows += [("Feedback", fb_text), ("Disturbance", disturbance_text(test, plan)),
             ("Record", f"{test.duration_s:g} s, the disturbance at {test.start_s:g} s")]
    if test.mode == "closed_loop":
        rows.append(("PSS emulation", "on" if test.pss else "off"))
    if test.governor is not None:
        changes = {k: v for k, v in test.governor.model_dump().items() if v is not None}
        if changes:
            rows.append(("Governor settings changed",
                         ", ".join(f"{k} = {v:g}" for k, v in changes.items())))
    if test.panel.delta_p0_mw or test.panel.delta_f0_pu:
        rows.append(("Controller panel", f"Delta P0 = {test.panel.delta_p0_mw:g} MW, "
                                         f"Delta F0 = {test.panel.delta_f0_pu:g} pu"))
    return rows


def initial_rows(plan, test, entry, res) -> list[tuple[str, str, str, str]]:
    """Initial conditions: (quantity, planned, model, record); ``entry`` is the test's in the
    manifest, ``res`` its :class:`~campaign.analysis.records.TestResult`."""
    u = plan.unit
    op = test.operating_point
    ic = entry.get("initial_conditions") or {}
    ic = ic.get("model", ic)  # the manifest gives the model's steady state under 'model'
    if not ic:  # no steady state recorded: compute the model's for the operating point
        from dataclasses import asdict

        from ...simulator import initial_conditions

        try:
            ic = asdict(initial_conditions(plan, test)[0])
        except CampaignError:
            ic = {}
    def rec(sig, scale, decimals=1):
        v = res.figures.initial(sig)
        return fmt_fixed(v * scale, decimals) if v is not None else "–"

    gross = op.gross_head_m or u.gross_head_m
    return [
        ("Power P0 [MW]", fmt_fixed(op.power_mw), fmt_fixed(ic.get("power_mw")),
         rec("TU_pelec", u.rated_turbine_power_mw)),
        ("Power [% of rated MVA]",
         fmt_fixed(100 * op.power_mw / u.rated_mva) if op.power_mw else "–",
         fmt_fixed(100 * ic["power_mw"] / u.rated_mva) if ic.get("power_mw") else "–",
         rec("TU_pelec", 100 * u.rated_turbine_power_mw / u.rated_mva)),
        ("Servomotor stroke [%]", fmt_fixed(op.stroke_pct),
         fmt_fixed(100 * ic["stroke_pu"]) if ic.get("stroke_pu") is not None else "–",
         rec("gate", 100.0)),
        ("Gross head [m]", fmt_fixed(gross), fmt_fixed(ic.get("gross_head_m")), "–"),
        ("Net head [m]", "–", fmt_fixed(ic.get("net_head_m"), 2),
         rec("head", u.rated_net_head_m, 2)),
        ("Water flow [m³/s]", "–", fmt_fixed(ic.get("flow_m3s")), rec("flow", u.rated_flow_m3s)),
    ]


def anticipated(test) -> list[dict]:
    """The plan's anticipated results: their text and the check they are judged by."""
    out = []
    for e in test.anticipated:
        at = f" at {fmt_value(e.frequency_hz)} Hz" if e.frequency_hz is not None else ""
        out.append({"text": e.text or f"{e.metric} of {e.signal or 'the test'}",
                    "check": f"{e.metric} ({e.signal or 'test'}){at} {fmt_expected(e)}"
                    if e.metric else ""})
    return out


def expectation_rows(res) -> list[dict]:
    """The anticipated and actual results with their verdicts, each metric's unit, and for
    a result not judged or not computed the reason."""
    rows = []
    for e in res.expectations:
        check = ""
        if e.metric:
            check = f"{e.metric} ({e.signal or 'test'})"
            if e.frequency_hz is not None:
                check += f" at {fmt_value(e.frequency_hz)} Hz"
        rows.append({
            "text": e.text or "",
            "check": check,
            "expected": fmt_expected(e) if e.metric else DASH,
            "actual": fmt_actual(e.metric, e.actual),
            "unit": "" if e.unit in (None, "yes/no") else e.unit,
            "verdict": e.verdict or "",
            "reason": e.reason or "",
        })
    return rows


def computed_rows(test, res) -> tuple[list, list]:
    """The computed figures: (step table rows, other figures as (label, value, unit))."""
    figs = res.figures
    step_rows = []
    shown = ("freq_dev", "pid_out", "gate", "TU_pelec", "TU_pmec")
    if test.mode == "closed_loop":
        shown += ("Sim_pelec",)
    for sig, f in (figs.step or {}).items():
        if sig not in shown:
            continue
        step_rows.append([SIGNAL_TEXT.get(sig, sig)] + step_cells(f))
    rows = []

    def add(label, value, unit, scale=None):
        if value is not None:
            rows.append((label, fmt_value(value, scale=scale), unit))

    if test.disturbance.kind != "load_step":
        jump = figs.pid_immediate_jump_pu
        if jump == 0.0:  # within the resolution: no jump
            rows.append(("PID output immediate jump", "none", ""))
        else:
            add("PID output immediate jump", jump, "pu")
        add("Rate of PID output change (0.5-5 s)", figs.pid_rate_per_s, "pu/s")
    add("Largest gate speed", figs.gate_max_rate_pu_per_s, "pu/s")
    add("Gate delay after the PID output", figs.gate_delay_after_pid_s, "s")
    add("Power delay after the gate (at half change)", figs.power_delay_after_gate_s, "s")
    hammers = figs.water_hammer or {}
    for sig in [k for k in ("TU_pelec", "pmec", "TU_pmec") if k in hammers][:1]:
        wh = hammers[sig]
        if wh.depth_pu:
            rows.append((f"Water hammer on {sig}: depth", fmt_value(wh.depth_pu), "pu"))
            rows.append((f"Water hammer on {sig}: share of the final change",
                         fmt_value(wh.depth_pct_of_change, 3), "%"))
            rows.append((f"Water hammer on {sig}: time to its extreme",
                         fmt_value(wh.time_to_extreme_s, 3), "s"))
            rows.append((f"Water hammer on {sig}: duration", fmt_value(wh.duration_s, 3), "s"))
        elif wh.depth_pu == 0.0:
            rows.append((f"Water hammer on {sig}", "none", ""))
    droop = figs.droop
    if droop is not None and droop.measured_droop_pu is not None:
        rows.append(("Measured permanent droop", fmt_value(droop.measured_droop_pu, scale=0.05),
                     "pu"))
        rows.append(("Permanent droop setting", fmt_value(droop.setting_pu), "pu"))
    freq_scale = row_scale(figs.freq_min_pu, figs.freq_max_pu, figs.freq_final_pu)
    add("Lowest frequency deviation", figs.freq_min_pu, "pu", freq_scale)
    add("Highest frequency deviation", figs.freq_max_pu, "pu", freq_scale)
    add("Final frequency deviation", figs.freq_final_pu, "pu", freq_scale)
    if figs.stable is not None:
        rows.append(("Stable", fmt_value(bool(figs.stable)), ""))
    add("Disturbance stopped at a limit", figs.stop_time_s, "s")
    add("Resonance of the electric power", figs.resonance_hz, "Hz")
    for sig, inv in (figs.phase_inversions_hz or {}).items():
        if inv:
            rows.append((f"Phase inversions of {sig}", ", ".join(fmt_value(x, 3) for x in inv),
                         "Hz"))
    for sig, r in (figs.sinus or {}).items():
        rows.append((f"{SIGNAL_TEXT.get(sig, sig)}: gain at {fmt_value(r.frequency_hz)} Hz",
                     fmt_value(r.gain), "pu/pu"))
        rows.append((f"{SIGNAL_TEXT.get(sig, sig)}: phase", fmt_value(r.phase_deg, 3), "deg"))
    return step_rows, rows
