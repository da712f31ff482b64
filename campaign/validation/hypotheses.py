"""The library of structural hypotheses: what can make the plan's model differ from the unit.

Each hypothesis is a model extension with physically meaningful parameters (units in their
names, bounds from physics), the signature it leaves in the residuals, and the tests that
identify it. ``apply(plan, values)`` returns the plan with the extension switched on.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..model.hydraulics import G_M_S2
from ..plan.schema import Plan


@dataclass(frozen=True)
class Parameter:
    """A fitted parameter: its name with its unit, physical bounds and a starting value."""

    name: str
    lower: float
    upper: float
    start: Callable[[Plan], float]
    description: str


@dataclass(frozen=True)
class Hypothesis:
    """A named model extension."""

    name: str
    parameters: tuple[Parameter, ...]
    apply: Callable[[Plan, dict], Plan]
    signature: str
    identified_by: str

    def start(self, plan: Plan) -> dict:
        return {p.name: float(np.clip(p.start(plan), p.lower, p.upper)) for p in self.parameters}


def _set(plan: Plan, section: str, **changes) -> Plan:
    return plan.model_copy(update={section: getattr(plan, section).model_copy(update=changes)})


def _extension(plan: Plan, **changes) -> Plan:
    return _set(plan, "extensions", **changes)


def _elastic(plan: Plan, v: dict) -> Plan:
    from ..plan.schema import ElasticWaterColumn

    te = v["wave_travel_time_s"]
    seg = int(np.clip(te / (5 * plan.simulation.step_s), 2, 10))
    return _extension(plan, elastic_water_column=ElasticWaterColumn(wave_travel_time_s=te, segments=seg))


def _surge(plan: Plan, v: dict) -> Plan:
    from ..plan.schema import SurgeTank

    u = plan.unit
    area = 1.0  # the tunnel's length and section only enter through L / A
    length = v["tunnel_water_starting_time_s"] * G_M_S2 * u.rated_net_head_m * area / u.rated_flow_m3s
    tank = v["tank_filling_time_s"] * u.rated_flow_m3s / u.rated_net_head_m
    return _extension(plan, surge_tank=SurgeTank(tunnel_length_m=length, tunnel_area_m2=area,
                                                  tank_area_m2=tank))


def _tailwater(plan: Plan, v: dict) -> Plan:
    from ..plan.schema import TailwaterRise

    return _extension(plan, tailwater_rise=TailwaterRise(rise_m_per_m3s=v["rise_m_per_m3s"],
                                                         lag_s=v["lag_s"]))


def _characteristic(plan: Plan, v: dict) -> Plan:
    """Scale the flow at every stroke by ``flow_gain`` and the power by ``power_gain``."""
    kq, kp = v["flow_gain"], v["power_gain"]
    ch = plan.unit.characteristics
    if ch.polynomial is not None:
        p = ch.polynomial
        n = len(p.power_vs_flow) - 1
        # P'(q) = kp P(q / kq): coefficient of q^i divided by kq^i
        pq = [c * kp / kq ** (n - i) for i, c in enumerate(p.power_vs_flow)]
        new = p.model_copy(update={
            "flow_vs_stroke": [c * kq for c in p.flow_vs_stroke],
            "power_vs_flow": pq,
            "power_vs_stroke": None if p.power_vs_stroke is None else [c * kp for c in p.power_vs_stroke],
        })
        chars = ch.model_copy(update={"polynomial": new})
    else:
        t = ch.table
        chars = ch.model_copy(update={"table": t.model_copy(update={
            "flow_m3s": [q * kq for q in t.flow_m3s], "power_mw": [pw * kp for pw in t.power_mw]})})
    return _set(plan, "unit", characteristics=chars)


LIBRARY: tuple[Hypothesis, ...] = (
    Hypothesis(
        "servo_dead_time",
        (Parameter("dead_time_s", 0.0, 1.0, lambda p: 0.1, "dead time of the servomotor"),),
        lambda p, v: _extension(p, servo_dead_time_s=v["dead_time_s"]),
        "the gate starts moving later than the PID output; every transient of gate and power lags",
        "any frequency step or load step (gate against PID output)",
    ),
    Hypothesis(
        "opening_rate_limit",
        (Parameter("opening_rate_pu_per_s", 0.005, 1.0,
                   lambda p: 0.5 * p.servo.opening_rate_pu_per_s, "maximum opening speed"),),
        lambda p, v: _set(p, "servo", opening_rate_pu_per_s=v["opening_rate_pu_per_s"]),
        "the gate opens along a straight line slower than the model; closing is right",
        "a large negative frequency step or positive load step",
    ),
    Hypothesis(
        "closing_rate_limit",
        (Parameter("closing_rate_pu_per_s", 0.005, 1.0,
                   lambda p: 0.5 * p.servo.closing_rate_pu_per_s, "maximum closing speed"),),
        lambda p, v: _set(p, "servo", closing_rate_pu_per_s=v["closing_rate_pu_per_s"]),
        "the gate closes along a straight line slower than the model; opening is right",
        "a large positive frequency step or negative load step",
    ),
    Hypothesis(
        "backlash",
        (Parameter("backlash_pu", 0.0, 0.05, lambda p: 0.005, "linkage backlash"),),
        lambda p, v: _extension(p, backlash_pu=v["backlash_pu"]),
        "the power does not follow small reversals of the stroke; flat spots at each reversal",
        "the sinus (Test #3) or small steps of both signs",
    ),
    Hypothesis(
        "frequency_dead_band",
        (Parameter("dead_band_pu", 0.0, 0.005, lambda p: 0.0005, "frequency dead band, half width"),),
        lambda p, v: _set(p, "governor", dead_band_pu=v["dead_band_pu"]),
        "small frequency deviations give a smaller response than the model, large ones a shifted one",
        "the +/-0.001 pu steps beside the +/-0.005 pu ones",
    ),
    Hypothesis(
        "water_starting_time",
        (Parameter("water_starting_time_s", 0.2, 6.0, lambda p: 1.2 * p.unit.tw_s,
                   "water starting time"),),
        lambda p, v: _set(p, "unit", water_starting_time_s=v["water_starting_time_s"], conduits=None),
        "the water hammer (the first power move against the gate) is deeper or shallower and "
        "longer or shorter than the model's",
        "a gate-control ramp (Tests #12-#13) or any fast gate movement",
    ),
    Hypothesis(
        "elastic_water_column",
        (Parameter("wave_travel_time_s", 0.05, 1.0, lambda p: 0.25, "wave travel time L/a"),),
        _elastic,
        "a resonance of power and head at 1/(4 Te) that the rigid column does not have",
        "the frequency sweep above 0.3 Hz (Test #2)",
    ),
    Hypothesis(
        "surge_tank",
        (Parameter("tunnel_water_starting_time_s", 1.0, 60.0, lambda p: 10.0,
                   "headrace tunnel water starting time"),
         Parameter("tank_filling_time_s", 20.0, 3000.0, lambda p: 300.0,
                   "surge chamber storage constant A_s Hr / Qr")),
        _surge,
        "a slow oscillation of power after a step (tens of seconds to minutes)",
        "long load or frequency steps (several minutes)",
    ),
    Hypothesis(
        "tailwater_rise",
        (Parameter("rise_m_per_m3s", 0.0, 0.05, lambda p: 0.005, "tailwater rise with flow"),
         Parameter("lag_s", 0.0, 120.0, lambda p: 10.0, "time constant of the level")),
        _tailwater,
        "the power settles below the model's after an opening (the net head falls with the flow)",
        "long steps with power feedback, or the steady-state monitoring at several flows",
    ),
    Hypothesis(
        "power_transducer_lag",
        (Parameter("lag_s", 0.0, 2.0, lambda p: 0.2, "first-order lag of the power measurement"),),
        lambda p, v: _extension(p, power_transducer_lag_s=v["lag_s"]),
        "the measured power lags the model's mechanical power by a fixed time constant",
        "the sweep (phase of power above 0.5 Hz) or a gate-control ramp",
    ),
    Hypothesis(
        "turbine_characteristic",
        (Parameter("flow_gain", 0.8, 1.2, lambda p: 1.0, "flow at a stroke over the plan's"),
         Parameter("power_gain", 0.8, 1.2, lambda p: 1.0, "power at a stroke over the plan's")),
        _characteristic,
        "gate and power settle at other levels than the model's for the same change",
        "the steady-state monitoring at several strokes (section 6.2)",
    ),
)
"""Every hypothesis the diagnosis tries, by name."""

BY_NAME = {h.name: h for h in LIBRARY}


def apply_all(plan: Plan, fitted: dict[str, dict]) -> Plan:
    """The plan with every fitted hypothesis switched on (name -> parameter values)."""
    for name, values in fitted.items():
        plan = BY_NAME[name].apply(plan, values)
    return plan
