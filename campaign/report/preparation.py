"""Preparation before tests (methodology, section 3): what the plan holds of the data to
collect, the rated values, the characteristics like Table 1 and the steady-state points.

Each checklist item gets a status:

* ``present``: the plan states it;
* ``computed``: the plan gives what it is computed from (Tw from the conduits, Equation 1;
  P(G) from P(Q(G)));
* ``default``: the plan leaves it out and the model uses a default (a12 = 0, a linear valve,
  the grid's defaults); to check;
* ``to confirm``: the plan cannot express it (the governor's documentation, the calibration
  of the signals, the source of the frequency signal): to confirm on site.

Only ``present`` and ``computed`` are complete; the others are flagged in the report and on
the daily planning.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.hydraulics import head_loss_coefficient_pu
from ..model.steady_state import state_at_power, state_at_stroke
from ..model.turbine import characteristics_from_plan

STATUS_TEXT = {
    "present": "present",
    "computed": "computed",
    "default": "default used",
    "to confirm": "to confirm on site",
}
COMPLETE = {"present", "computed"}


@dataclass(frozen=True)
class ChecklistItem:
    """One item of section 3's checklist."""

    group: str
    item: str
    status: str
    value: str
    note: str = ""

    @property
    def status_text(self) -> str:
        return STATUS_TEXT[self.status]

    @property
    def flagged(self) -> bool:
        return self.status not in COMPLETE


def _set(model, key) -> bool:
    return key in model.model_fields_set


def checklist(plan) -> list[ChecklistItem]:
    """Section 3's checklist against the plan, item by item, in the methodology's order."""
    u, gov, servo = plan.unit, plan.governor, plan.servo
    ch = u.characteristics
    turbine = "Turbine model"
    items = [
        ChecklistItem(turbine, "Generator rated MVA", "present", f"{u.rated_mva:g} MVA"),
        ChecklistItem(turbine, "Rated net head", "present", f"{u.rated_net_head_m:g} m"),
        ChecklistItem(turbine, "Rated water flow", "present", f"{u.rated_flow_m3s:g} m³/s"),
        ChecklistItem(turbine, "Rated turbine power", "present",
                      f"{u.rated_turbine_power_mw:g} MW"),
    ]
    if ch.polynomial is not None:
        p = ch.polynomial
        items += [
            ChecklistItem(turbine, "Water flow vs gate servomotor position", "present",
                          "polynomial (Equation 8)"),
            ChecklistItem(turbine, "Power vs water flow", "present", "polynomial (Equation 9)"),
            ChecklistItem(turbine, "Power vs gate servomotor position",
                          "present" if p.power_vs_stroke is not None else "computed",
                          "polynomial (Equation 10)" if p.power_vs_stroke is not None
                          else "P(Q(G)) from Equations 8-9"),
        ]
    else:
        n = len(ch.table.flow_m3s)
        for name in ("Water flow vs gate servomotor position", "Power vs water flow",
                     "Power vs gate servomotor position"):
            items.append(ChecklistItem(turbine, name, "present", f"table of {n} rows (Table 1)"))
    if u.water_starting_time_s is not None:
        items.append(ChecklistItem(turbine, "Water starting time", "present",
                                   f"{u.tw_s:.2f} s (stated)"))
    else:
        items.append(ChecklistItem(turbine, "Water starting time", "computed",
                                   f"{u.tw_s:.2f} s from {len(u.conduits)} conduit segment(s), "
                                   "Equation 1"))
    items += [
        ChecklistItem(turbine, "Head loss at rated flow and rated head", "present",
                      f"{u.head_loss_at_rated_flow_m:g} m"),
        ChecklistItem(turbine, "Gross head", "present", f"{u.gross_head_m:g} m"),
        ChecklistItem(turbine, "Inertia constant", "present",
                      f"H = {u.inertia_constant_s:g} s on {u.rated_mva:g} MVA"),
        ChecklistItem(turbine, "Quadrature axis reactance Xq", "present", f"{u.xq_pu:g} pu"),
        ChecklistItem(turbine, "Armature resistance Ra", "present", f"{u.ra_pu:g} pu"),
    ]
    for key, label in (("a12", "Flow variation with speed a12 (Equation 5)"),
                       ("ab22", "Power variation with speed ab22 (Equation 7)")):
        value = getattr(u, key)
        items.append(ChecklistItem(turbine, label, "present" if _set(u, key) else "default",
                                   f"{value:g}", "" if _set(u, key) else "not in the plan: 0"))
    grid = plan.grid
    if grid.tu_pelec == "mechanical":
        grid_value = "TU_pelec is the mechanical power (no swing)"
    else:
        grid_value = f"X = {grid.reactance_pu:g} pu, D = {grid.damping_pu:g} pu"
        if grid.uncertain:
            grid_value += ", uncertain (calibrated)"
    items.append(ChecklistItem(
        turbine, "Grid reactance and damping (power oscillation)",
        "present" if _set(plan, "grid") else "default", grid_value,
        "" if _set(plan, "grid") else "no grid section: the model's defaults"))

    governor = "Speed governor model"
    recordings = [t for t in plan.tests if t.recording is not None]
    items.append(ChecklistItem(
        governor, "Model recognized from the manufacturer's documentation", "to confirm",
        f"PID, {gov.feedback} feedback, R = {100 * gov.permanent_droop_pu:g} %"
        + ("" if gov.derivative_on == "error" else
           ", derivative on the frequency" if gov.derivative_on == "frequency" else
           f", derivative on the frequency and {1 - float(gov.derivative_on):.3g} of the droop"),
        "the plan gives a model; check it against the documentation"))
    n_channels = sum(len(t.recording.channels) for t in recordings)
    items.append(ChecklistItem(
        governor, "Calibration of the input/output signals", "to confirm",
        f"{n_channels} recorded channel(s) with units and scaling" if recordings else "",
        "the plan gives the recordings' units and scaling, not the governor's own "
        "calibrations" if recordings else "not expressible in the plan"))
    items.append(ChecklistItem(
        governor, "Gate servomotor stroke at 0 % and 100 %", "present",
        f"{u.stroke_closed_mm:g} mm / {u.stroke_open_mm:g} mm",
        "determine with great accuracy on site"))
    freq_channels = sorted({t.recording.channels["freq_dev"].name for t in recordings
                            if "freq_dev" in t.recording.channels})
    items.append(ChecklistItem(
        governor, "Source of the frequency/speed signal", "to confirm",
        "recorded as " + ", ".join(freq_channels) if freq_channels else "",
        "the governor's frequency or speed measurement is not expressible in the plan"))
    items.append(ChecklistItem(
        governor, "Distributing valve characteristic (Figure 7)",
        "present" if servo.valve_characteristic is not None else "default",
        f"{len(servo.valve_characteristic.opening_pu)} points"
        if servo.valve_characteristic is not None else "linear valve",
        "" if servo.valve_characteristic is not None else "no valve_characteristic in the plan"))
    if any(t.pss for t in plan.tests):
        items.append(ChecklistItem(
            governor, "PSS emulator settings (Table 2)", "present",
            f"{len(plan.pss.bands)} band(s)"))
    return items


def rated_values(plan) -> list[tuple[str, str, str]]:
    """The rated-values table: (quantity, value, unit)."""
    u = plan.unit
    phi = head_loss_coefficient_pu(u.head_loss_at_rated_flow_m, u.rated_net_head_m)
    rows = [
        ("Generator rated apparent power", f"{u.rated_mva:g}", "MVA"),
        ("Rated turbine power (power base)", f"{u.rated_turbine_power_mw:g}", "MW"),
        ("Rated net head Hr (head base)", f"{u.rated_net_head_m:g}", "m"),
        ("Rated water flow Qr (flow base)", f"{u.rated_flow_m3s:g}", "m³/s"),
        ("Rated efficiency", f"{100 * u.rated_efficiency_pu:g}", "%"),
        ("Rated frequency", f"{u.rated_frequency_hz:g}", "Hz"),
        ("Gross head", f"{u.gross_head_m:g}", "m"),
        ("Head loss at rated flow", f"{u.head_loss_at_rated_flow_m:g}", "m"),
        ("Friction-loss coefficient φ (Equation 3)", f"{phi:.4f}", "pu"),
        ("Water starting time Tw" + ("" if u.water_starting_time_s else " (Equation 1)"),
         f"{u.tw_s:.3f}", "s"),
        ("Inertia constant H", f"{u.inertia_constant_s:g}", f"s on {u.rated_mva:g} MVA"),
        ("Quadrature-axis reactance Xq", f"{u.xq_pu:g}", f"pu on {u.rated_mva:g} MVA"),
        ("Armature resistance Ra", f"{u.ra_pu:g}", f"pu on {u.rated_mva:g} MVA"),
        ("Servomotor stroke at 0 % / 100 %", f"{u.stroke_closed_mm:g} / {u.stroke_open_mm:g}",
         "mm"),
    ]
    return rows


def conduits(plan) -> list[tuple[str, str, str, str]]:
    """The conduit segments: (name, length m, area m2, L/S 1/m)."""
    if not plan.unit.conduits:
        return []
    return [(c.name or f"segment {i + 1}", f"{c.length_m:g}", f"{c.area_m2:g}",
             f"{c.length_m / c.area_m2:.3f}") for i, c in enumerate(plan.unit.conduits)]


FLAGS = {
    "below no-load": ("†", "below no-load: the curves give a negative power, or a flow below "
                           "the no-load flow, at this stroke; the unit produces no power "
                           "there, and the value is the curves' extrapolation, not an "
                           "operating point"),
    "outside the data": ("‡", "outside the strokes of the plan's characteristics table: the "
                              "value is extrapolated linearly beyond its last row"),
}
"""A characteristic value that is not the unit's: its marker and its footnote."""


def characteristic_flag(plan, stroke_pu: float, flow_pu: float, power_pu: float) -> str | None:
    """Why a point of the characteristics is not the unit's (a key of :data:`FLAGS`), or None.

    ``below no-load``: the power is negative, or the flow below the no-load flow (the flow at
    which Equation 9 gives no power); ``outside the data``: the stroke is beyond the rows of
    the plan's characteristics table, where the curves are extended linearly.
    """
    u = plan.unit
    table = u.characteristics.table
    if table is not None:
        g = (np.asarray(u.stroke_pu(table.stroke_mm), dtype=float) if table.stroke_mm is not None
             else np.asarray(table.stroke_pct, dtype=float) / 100.0)
        if stroke_pu < g.min() - 1e-9 or stroke_pu > g.max() + 1e-9:
            return "outside the data"
    no_load = characteristics_from_plan(u).no_load_flow_pu()
    if power_pu < 0 or flow_pu < no_load - 1e-9:
        return "below no-load"
    return None


def flag_fields(plan, stroke_pu: float, flow_pu: float, power_pu: float) -> dict:
    """A table row's ``flag`` (a key of :data:`FLAGS` or None) and ``marker`` ("" if none)."""
    flag = characteristic_flag(plan, stroke_pu, flow_pu, power_pu)
    return {"flag": flag, "marker": FLAGS[flag][0] if flag else ""}


def footnotes(rows) -> list[tuple[str, str]]:
    """The footnotes of the flags a table's rows carry: (marker, text), in :data:`FLAGS`'
    order."""
    used = {r["flag"] for r in rows if r.get("flag")}
    return [FLAGS[k] for k in FLAGS if k in used]


def characteristic_strokes(plan) -> np.ndarray:
    """Strokes of the characteristics table [pu]: the table's rows, or every 10 %."""
    u = plan.unit
    t = u.characteristics.table
    if t is not None:
        if t.stroke_mm is not None:
            return np.asarray(u.stroke_pu(t.stroke_mm), dtype=float)
        return np.asarray(t.stroke_pct, dtype=float) / 100.0
    return np.linspace(0.1, 1.0, 10)


def characteristics_table(plan) -> list[dict]:
    """Table 1: stroke (mm, %), flow (m3/s, pu), power (MW, pu) at rated head, each row
    with its ``flag`` and ``marker`` (:func:`flag_fields`: below no-load, outside the data)."""
    u = plan.unit
    ch = characteristics_from_plan(u)
    rows = []
    for g in characteristic_strokes(plan):
        q = float(ch.flow_of_stroke(g))
        p = float(ch.power_at_rated_head_pu(g))
        rows.append({
            "stroke_mm": float(u.stroke_mm(g)), "stroke_pct": 100 * g,
            "flow_m3s": q * u.rated_flow_m3s, "flow_pu": q,
            "power_mw": p * u.rated_turbine_power_mw, "power_pu": p,
            **flag_fields(plan, g, q, p),
        })
    return rows


def steady_state_points(plan) -> list[dict]:
    """The steady-state monitoring points of section 6.2 with the values the preparation
    data lead to expect at the campaign's gross head (the model's steady state), each row
    with its ``flag`` and ``marker`` (:func:`flag_fields`)."""
    u = plan.unit
    ch = characteristics_from_plan(u)
    phi = head_loss_coefficient_pu(u.head_loss_at_rated_flow_m, u.rated_net_head_m)
    gross = plan.steady_state.gross_head_m or u.gross_head_m
    strokes = [s / 100.0 for s in plan.steady_state.strokes_pct]
    rows = []
    for g in strokes:
        st = state_at_stroke(ch, g, gross / u.rated_net_head_m, phi,
                             head_exponent=u.power_head_exponent)
        rows.append({
            "stroke_pct": 100 * g, "stroke_mm": float(u.stroke_mm(g)),
            "gross_head_m": gross, "net_head_m": st.head_pu * u.rated_net_head_m,
            "flow_m3s": st.flow_pu * u.rated_flow_m3s,
            "power_mw": st.power_pu * u.rated_turbine_power_mw,
            "power_rated_head_mw": float(ch.power_at_rated_head_pu(g)) * u.rated_turbine_power_mw,
            **flag_fields(plan, g, float(ch.flow_of_stroke(g)),
                          min(st.power_pu, float(ch.power_at_rated_head_pu(g)))),
        })
    for p_mw in plan.steady_state.powers_mw:
        try:
            st = state_at_power(ch, p_mw / u.rated_turbine_power_mw, gross / u.rated_net_head_m,
                                phi, head_exponent=u.power_head_exponent)
        except ValueError:
            continue  # unreachable at this head: the plan summary reports it
        rows.append({
            "stroke_pct": 100 * st.stroke_pu, "stroke_mm": float(u.stroke_mm(st.stroke_pu)),
            "gross_head_m": gross, "net_head_m": st.head_pu * u.rated_net_head_m,
            "flow_m3s": st.flow_pu * u.rated_flow_m3s, "power_mw": p_mw,
            "power_rated_head_mw": float(ch.power_at_rated_head_pu(st.stroke_pu))
            * u.rated_turbine_power_mw,
            **flag_fields(plan, st.stroke_pu, float(ch.flow_of_stroke(st.stroke_pu)),
                          float(ch.power_at_rated_head_pu(st.stroke_pu))),
        })
    return rows
