"""Plans for the export's known-answer tests, made from the example plan."""

from __future__ import annotations

from pathlib import Path

import yaml

from campaign.plan import parse_plan

EXAMPLE = Path(__file__).resolve().parents[2] / "plans" / "example.yaml"


def plan_from(change, numbers=(1, 4), duration_s=60.0):
    """The example plan with only the tests ``numbers`` (no recordings), ``duration_s``
    long, changed by ``change(data)``."""
    data = yaml.safe_load(EXAMPLE.read_text())
    data["tests"] = [t for t in data["tests"] if t["number"] in numbers]
    for t in data["tests"]:
        t["duration_s"] = duration_s
        t.pop("recording", None)
        t.pop("anticipated", None)
    change(data)
    return parse_plan(yaml.safe_dump(data, sort_keys=False), source="export-case.yaml")


def ideal_hygov(data) -> None:
    """A plan that is itself an ideal HYGOV: the IEEE classical turbine on a rigid column
    without friction at head 1, a PI with temporary droop (droop on the PI's own output, the
    HYGOV's desired gate), a servomotor that is one lag (1/kv), rates never reached.

    HYGOV's R = 0.05, r = 1/kp = 0.4, Tr = kp/ki = 5 s, Tf = 0 (no frequency transducer;
    HYGOV's shortest is 5 ms), Tg = 1/kv = 0.2 s, Tw = 1.495 s (Equation 1)."""
    data["unit"]["head_loss_at_rated_flow_m"] = 0.0
    data["unit"]["gross_head_m"] = data["unit"]["rated_net_head_m"]
    data["governor"].update(kp=2.5, ki_per_s=0.5, kd_s=0.0, feedback="pid_output",
                            frequency_transducer_s=0.0, permanent_droop_pu=0.05)
    data["servo"].update(valve_gain_per_s=5.0, valve_time_constant_s=0.0,
                         opening_rate_pu_per_s=1.0, closing_rate_pu_per_s=1.0)
    data["simulation"]["turbine_model"] = "ieee"
    for t in data["tests"]:
        t["feedback"] = "pid_output"
        t["operating_point"].pop("gross_head_m", None)
        t["operating_point"].pop("stroke_pct", None)


def plan_pid_as_wpidhy(data) -> None:
    """A plan whose own PID is a WPIDHY: PI (kd 0) with the droop on the electric power
    through the power transducer, a servomotor fast enough to follow (kv 100/s), the ideal
    linear turbine (1 - Tw s)/(1 + Tw s/2) of unit gain, TU_pelec the mechanical power."""
    data["governor"].update(kp=2.0, ki_per_s=0.4, kd_s=0.0, feedback="power",
                            power_transducer_s=0.5, frequency_transducer_s=0.0,
                            permanent_droop_pu=0.05)
    data["servo"].update(valve_gain_per_s=100.0, valve_time_constant_s=0.0,
                         opening_rate_pu_per_s=1.0, closing_rate_pu_per_s=1.0)
    data["simulation"]["turbine_model"] = "linear"
    data["grid"]["tu_pelec"] = "mechanical"
    for t in data["tests"]:
        t["feedback"] = "power"
        t["operating_point"].pop("stroke_pct", None)
