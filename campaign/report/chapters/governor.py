"""The speed governor model chapter: the governor's and the servomotor's settings and block
diagrams (Figures 5 and 6), the servomotor characteristic (Figure 7), the PSS emulator's
settings (Table 2) and its block diagram with the excitation system (Figure 21).
"""

from __future__ import annotations

import numpy as np

from ...model.extensions import REGISTRY
from .figure_list import FigureList

Row = tuple[str, str, str]
"""A settings row: (setting, value, unit)."""


def _derivative_on(value) -> str:
    if value == "error":
        return "the error (droop feedback included)"
    if value == "frequency":
        return "the frequency deviation only"
    return f"the frequency and {1 - float(value):.3g} of the droop term"


def settings_rows(plan) -> dict[str, list[Row]]:
    """The rows of the settings tables, by table: ``'governor'`` (the PID speed governor of
    Figure 5) and ``'servo'`` (the gate servomotor chain of Figure 6), each row (setting,
    value, unit).

    A derivative that does not act on the whole error (``governor.derivative_on``) adds its
    row after the derivative filter. The model extensions that the plan switches on add their
    own rows (:attr:`campaign.model.extensions.Extension.settings`): to the servomotor's table, the
    governor's, or a third table ``'extensions'`` (the conduits, the measured power); an
    extension that is off adds none.
    """
    gov, servo = plan.governor, plan.servo
    governor = [
        ("Proportional gain Kp", f"{gov.kp:g}", "pu stroke / pu frequency"),
        ("Integral gain Ki", f"{gov.ki_per_s:g}", "pu stroke / pu frequency / s"),
        ("Derivative gain Kd", f"{gov.kd_s:g}", "pu stroke · s / pu frequency"),
        ("Derivative filter Td", f"{gov.derivative_filter_s:g}", "s"),
        ("Permanent droop R", f"{gov.permanent_droop_pu:g}", "pu"),
        ("Droop feedback", gov.feedback, ""),
        ("Power transducer time constant", f"{gov.power_transducer_s:g}", "s"),
        ("Frequency transducer time constant Tf", f"{gov.frequency_transducer_s:g}", "s"),
        ("Frequency dead band (half width)", f"{gov.dead_band_pu:g}", "pu"),
        ("PID output limits", f"{gov.output_min_pu:g} … {gov.output_max_pu:g}", "pu stroke"),
    ]
    if gov.derivative_on != "error":  # the default structure adds no row
        governor.insert(4, ("Derivative acts on", _derivative_on(gov.derivative_on), ""))
    servo_rows = [
        ("Position loop gain Kv", f"{servo.valve_gain_per_s:g}", "1/s"),
        ("Distributing valve time constant Tv", f"{servo.valve_time_constant_s:g}", "s"),
        ("Valve characteristic", "table" if servo.valve_characteristic else "linear", ""),
        ("Maximum opening speed", f"{servo.opening_rate_pu_per_s:g}", "pu/s"),
        ("Maximum closing speed", f"{servo.closing_rate_pu_per_s:g}", "pu/s"),
        ("Position limits", f"{servo.position_min_pu:g} … {servo.position_max_pu:g}", "pu"),
    ]
    others = []
    tables = {"servo_command": servo_rows, "gate_to_water": servo_rows,
              "governor_frequency": governor}
    for e in REGISTRY:
        value = getattr(plan.extensions, e.key)
        if e.is_on(value):
            tables.get(e.point, others).extend(e.settings(value, plan))
    rows = {"governor": governor, "servo": servo_rows}
    if others:
        rows["extensions"] = others
    return rows


def diagram_blocks(plan, point: str) -> list[str]:
    """The blocks the extensions switched on at ``point`` add to its block diagram."""
    return [e.diagram(getattr(plan.extensions, e.key), plan) for e in REGISTRY
            if e.point == point and e.diagram is not None and e.is_on(getattr(plan.extensions, e.key))]


def pss_settings(plan) -> dict | None:
    """The PSS emulator's table: its frequency bands and its other settings (None without a
    ``pss`` section)."""
    pss = plan.pss
    if pss is None:
        return None
    return {
        "bands": [{"name": b.name, "washout_s": f"{b.washout_s:g}", "gain": f"{b.gain_pu:g}",
                   "lead_lags": ", ".join(f"({ll.lead_s:g} s / {ll.lag_s:g} s)"
                                          for ll in b.lead_lags) or "–"}
                  for b in pss.bands],
        "rows": [("Output limit", f"{pss.output_limit_pu:g}", "pu"),
                 ("Exciter gain KA", f"{pss.exciter_gain_pu:g}", "pu/pu"),
                 ("Voltage transducer TR", f"{pss.voltage_transducer_s:g}", "s"),
                 ("Load voltage coefficient Np", f"{pss.load_voltage_coefficient_np:g}",
                  "pu/pu")],
    }


def governor_chapter(plan) -> dict:
    """The chapter's tables (``settings`` in the templates); ``extensions`` is empty when no
    extension of that table is switched on."""
    return {"extensions": [], **settings_rows(plan), "pss": pss_settings(plan)}


def governor_figures(figures: FigureList, plan) -> dict:
    """Add Figures 5-7 to ``figures``: the governor's and the servomotor's block diagrams
    and the servomotor characteristic; and Figure 21, the PSS and the excitation system,
    when the plan has a ``pss`` section."""
    gov, servo = plan.governor, plan.servo
    figs = {}
    figs["governor"] = figures.governor_diagram(
        "fig-governor-diagram", "PID speed governor model block diagram",
        gov.kp, gov.ki_per_s, gov.kd_s, gov.derivative_filter_s,
        gov.permanent_droop_pu, gov.feedback, gov.frequency_transducer_s, gov.dead_band_pu,
        gov.output_min_pu, gov.output_max_pu, gov.power_transducer_s,
        frequency_blocks=diagram_blocks(plan, "governor_frequency"),
        derivative_frequency_share=gov.derivative_frequency_share)
    vc = servo.valve_characteristic
    figs["servo"] = figures.servo_diagram(
        "fig-servo-diagram", "Gate servomotor model",
        servo.valve_gain_per_s, servo.valve_time_constant_s, servo.opening_rate_pu_per_s,
        servo.closing_rate_pu_per_s, servo.position_min_pu, servo.position_max_pu,
        vc is not None, command_blocks=diagram_blocks(plan, "servo_command"),
        water_blocks=diagram_blocks(plan, "gate_to_water"))
    if vc is not None:
        opening, speed = np.asarray(vc.opening_pu), np.asarray(vc.speed_pu_per_s)
    else:
        lim = max(servo.opening_rate_pu_per_s, servo.closing_rate_pu_per_s) * 1.5
        opening = np.linspace(-lim, lim, 41)
        speed = opening
    figs["servo_curve"] = figures.servo_characteristic(
        "fig-servo-curve", "Gate servomotor characteristic curve",
        opening, speed, servo.opening_rate_pu_per_s, servo.closing_rate_pu_per_s, vc is not None)
    pss = plan.pss
    if pss is not None:
        figs["pss"] = figures.pss_diagram(
            "fig-pss-diagram", "PSS and excitation system model in the closed loop "
            "(islanded mode) tests",
            [(b.name, b.washout_s, b.gain_pu, [(ll.lead_s, ll.lag_s) for ll in b.lead_lags])
             for b in pss.bands],
            pss.output_limit_pu, pss.exciter_gain_pu, pss.voltage_transducer_s,
            pss.load_voltage_coefficient_np)
    return figs
