"""Campaign plans for the plant, written from its NAMEPLATE data only.

What the engineer knows before the tests: the generator's and turbine's rated values, the
gross head and the head loss, the conduits from the drawings, H, Xq and Ra, the stroke
calibration, the manufacturer's model-test characteristics (a Table-1-like table: close to
the plant's own curves, not equal to them: a small smooth scale-up error and rounding), the
governor's settings as set on the panel, the servomotor's rates from the vendor's datasheet,
and the PSS settings. The plant's hidden effects never enter here: pass the plant WITHOUT
them (:func:`tests.plant.campaign.plant_campaign` does).

The tests are the example's Tests #1-#6, shortened like ``tests/validation/campaigns.py``'s
SHORTENED (a 120 s step, a 200 s sweep 0.02-3 Hz, a 120 s sinus, 60 s load steps) and the
added tests 21-26 (small and large frequency steps, a fast gate-control ramp, a long step).
"""

from __future__ import annotations

import copy
import datetime
import math
from pathlib import Path

import yaml

from .params import PlantParams, rated_head_curves

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "plans" / "example.yaml"
STEP_S = 0.005

OPEN_LOOP_CHANNELS = {
    "freq_dev": {"name": "Delta_F_inj", "unit": "Hz"},
    "pid_out": {"name": "PID_out", "unit": "%"},
    "gate": {"name": "Gate_stroke", "unit": "mm"},
    "TU_pelec": {"name": "TU_pelec", "unit": "MW"},
    "TU_pmec": {"name": "TU_pmec", "unit": "MW"},
}
CLOSED_LOOP_CHANNELS = {
    "freq_dev": {"name": "Sim_freq_dev", "unit": "Hz"},
    "pid_out": {"name": "PID_out", "unit": "%"},
    "gate": {"name": "Gate_stroke", "unit": "mm"},
    "TU_pelec": {"name": "TU_pelec", "unit": "MW"},
    "TU_pmec": {"name": "TU_pmec", "unit": "MW"},
    "Sim_pmec": {"name": "Sim_pmec", "unit": "MW"},
    "Sim_pelec": {"name": "Sim_pelec", "unit": "MW"},
}

SHORTENED = {
    1: {"duration_s": 130},
    2: {"duration_s": 215,
        "disturbance": {"kind": "frequency_sweep", "start_hz": 0.02, "end_hz": 3.0,
                        "crest_pu": 0.005, "sweep_duration_s": 200}},
    3: {"duration_s": 130},
    4: {"duration_s": 65},
    5: {"duration_s": 65},
    6: {"duration_s": 65},
}


def _step(number, title, amplitude_pu, feedback, duration_s, power_mw=75.0) -> dict:
    return {"number": number, "title": title, "mode": "open_loop", "feedback": feedback,
            "operating_point": {"power_mw": power_mw},
            "disturbance": {"kind": "frequency_step", "amplitude_pu": amplitude_pu},
            "start_s": 10, "duration_s": duration_s}


ADDED_TESTS = (
    _step(21, "Positive frequency step +0.001 pu, power feedback", 0.001, "power", 70),
    _step(22, "Negative frequency step -0.001 pu, power feedback", -0.001, "power", 70),
    _step(23, "Large negative frequency step -0.01 pu, gate feedback", -0.01, "gate", 50,
          power_mw=60.0),
    _step(24, "Large positive frequency step +0.01 pu, gate feedback", 0.01, "gate", 50,
          power_mw=85.0),
    {"number": 25, "title": "Opening gate-control ramp 0.05 pu/s", "mode": "open_loop",
     "operating_point": {"power_mw": 75.0},
     "disturbance": {"kind": "gate_ramp", "rate_pu_per_s": 0.05, "ramp_duration_s": 2},
     "start_s": 10, "duration_s": 40},
    _step(26, "Long negative frequency step -0.005 pu, gate feedback", -0.005, "gate", 310),
    # a mass oscillation of up to 400 s needs a record that holds a whole period
    _step(27, "Very long negative frequency step -0.005 pu, gate feedback", -0.005, "gate", 500),
    # the methodology's sweep goes up to 5 Hz: its last decade, for a short penstock's resonance
    {"number": 28, "title": "Frequency sweep 0.5-5 Hz, gate feedback", "mode": "open_loop",
     "feedback": "gate", "operating_point": {"power_mw": 85.0},
     "disturbance": {"kind": "frequency_sweep", "start_hz": 0.5, "end_hz": 5.0,
                     "crest_pu": 0.005, "sweep_duration_s": 60},
     "start_s": 10, "duration_s": 75},
)

TABLE_STROKES_PCT = (20, 30, 40, 50, 60, 70, 80, 90, 100)


def model_test_table(p: PlantParams) -> dict:
    """The manufacturer's Table 1: the plant's curves at rated head with a scale-up error.

    Flow is read 0.4 % high at small openings falling to 0.2 % low at full gate, power
    0.3 % low near the best efficiency and exact at full gate; rounded to 0.1 m3/s and 0.1 MW.
    """
    flows, powers = [], []
    for pct in TABLE_STROKES_PCT:
        g = pct / 100.0
        q, pw = rated_head_curves(p, g)
        q *= 1.0 + 0.004 - 0.006 * (g - 0.2) / 0.8
        pw *= 1.0 - 0.003 * math.sin(math.pi * (g - 0.2) / 0.8 * 0.9 + 0.1)
        flows.append(round(q, 1))
        powers.append(round(pw, 1))
    return {"stroke_pct": list(TABLE_STROKES_PCT), "flow_m3s": flows, "power_mw": powers}


def nameplate_plan(p: PlantParams, step_s: float = STEP_S,
                   table_from: PlantParams | None = None) -> dict:
    """The plan's sections from the plant's nameplate and panel (no test yet).

    ``table_from``: the unit whose curves the manufacturer's model test measured (the
    nameplate's if absent): a unit whose efficiency hill is not the nameplate plant's has its
    own Table 1.
    """
    pb = p.rated_turbine_mw
    plan = {
        "campaign": {"title": "Speed governor tests on the independent plant",
                     "plant": "Independent test plant", "unit": "Unit 1",
                     "engineer": "Commissioning engineer", "start_date": datetime.date(2027, 3, 8),
                     "days": 3, "hours_per_day": 8, "revision": "A"},
        "unit": {
            "rated_mva": p.rated_mva, "rated_turbine_power_mw": pb,
            "rated_net_head_m": p.rated_head_m, "rated_flow_m3s": p.rated_flow_m3s,
            "rated_efficiency_pu": p.rated_efficiency,
            "rated_frequency_hz": p.rated_frequency_hz, "gross_head_m": p.gross_head_m,
            "head_loss_at_rated_flow_m": p.head_loss_m,
            "conduits": [{"name": c.name, "length_m": c.length_m, "area_m2": c.area_m2}
                         for c in p.conduits],
            "inertia_constant_s": p.inertia_s, "xq_pu": p.xq_pu, "ra_pu": p.ra_pu,
            "a12": 0.0, "ab22": 0.0,
            "stroke_closed_mm": p.stroke_closed_mm, "stroke_open_mm": p.stroke_open_mm,
            "characteristics": {"table": model_test_table(table_from or p)},
        },
        "governor": {
            "kp": p.kp, "ki_per_s": p.ki_per_s, "kd_s": p.kd_s,
            "derivative_filter_s": p.derivative_filter_s, "permanent_droop_pu": p.droop,
            "feedback": p.feedback, "power_transducer_s": p.power_transducer_s,
            "frequency_transducer_s": p.frequency_transducer_s, "dead_band_pu": p.dead_band_pu,
            "output_min_pu": p.output_min, "output_max_pu": p.output_max,
        },
        "servo": {
            "valve_gain_per_s": p.valve_gain_per_s,
            "valve_time_constant_s": p.valve_time_constant_s,
            "opening_rate_pu_per_s": p.opening_rate_pu_s,
            "closing_rate_pu_per_s": p.closing_rate_pu_s,
            "position_min_pu": p.gate_min, "position_max_pu": p.gate_max,
        },
        "island": {"load_damping_pu": p.island_load_damping_pu, "dpm_dw_pu": p.island_dpm_dw_pu,
                   "freq_dev_min_pu": p.island_freq_min_pu,
                   "freq_dev_max_pu": p.island_freq_max_pu},
        # the engineer's estimate of the grid: nameplate reactance, damping on the turbine base
        "grid": {"reactance_pu": 0.25, "damping_pu": round(p.damper_pu * p.rated_mva / pb, 3)},
        "pss": {
            "bands": [{"name": "low", "washout_s": b.washout_s, "gain_pu": b.gain_pu,
                       "lead_lags": [{"lead_s": t1, "lag_s": t2} for t1, t2 in b.lead_lags]}
                      for b in p.pss_bands],
            "output_limit_pu": p.pss_limit_pu, "exciter_gain_pu": p.exciter_gain,
            "voltage_transducer_s": p.voltage_transducer_s,
            "load_voltage_coefficient_np": p.load_np,
        },
        "bench": {"pelec_filter_s": p.pelec_filter_s, "pmec_estimator_s": p.pmec_estimator_s},
        "simulation": {"step_s": step_s, "sample_rate_hz": 100},
        "tests": [],
    }
    return plan


def campaign_tests(map_head: bool = False) -> list[dict]:
    """Tests #1-#6 of the example (shortened) and the added tests 21-28, with recordings;
    ``map_head``: the plan maps the net head the bench records in every CSV file (otherwise
    only Test #28's, the others' an unmapped channel)."""
    example = yaml.safe_load(EXAMPLE.read_text())
    tests = []
    for t in example["tests"]:
        if t["number"] > 6:
            continue
        t = copy.deepcopy(t)
        t.update(copy.deepcopy(SHORTENED[t["number"]]))
        t.pop("recording", None)
        closed = t["mode"] == "closed_loop"
        chans = copy.deepcopy(CLOSED_LOOP_CHANNELS if closed else OPEN_LOOP_CHANNELS)
        if t.get("pss"):
            chans["pss_dv"] = {"name": "PSS_dV", "unit": "pu"}
        ext = "cfg" if t["number"] == 4 else "csv"
        t["recording"] = {"file": f"bench/test{t['number']}.{ext}", "channels": chans}
        if ext == "csv":
            t["recording"]["time_channel"] = "Time"
            if map_head:
                chans["head"] = {"name": "Net_head", "unit": "m"}
        tests.append(t)
    for added in ADDED_TESTS:
        t = copy.deepcopy(added)
        t["recording"] = {"file": f"bench/test{t['number']}.csv", "time_channel": "Time",
                          "channels": copy.deepcopy(OPEN_LOOP_CHANNELS)}
        if t["number"] == 28 or map_head:  # the spiral case's pressure, read as the net head
            t["recording"]["channels"]["head"] = {"name": "Net_head", "unit": "m"}
        tests.append(t)
    return tests


def write_plan(folder, p: PlantParams, tests=None, step_s: float = STEP_S,
               table_from: PlantParams | None = None, map_head: bool = False) -> Path:
    """Write ``folder/plan.yaml`` from the nameplate, with the chosen tests (all if None);
    ``table_from`` see :func:`nameplate_plan`, ``map_head`` :func:`campaign_tests`."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    plan = nameplate_plan(p, step_s, table_from)
    every = campaign_tests(map_head)
    plan["tests"] = [t for t in every if tests is None or t["number"] in set(tests)]
    path = folder / "plan.yaml"
    path.write_text(yaml.safe_dump(plan, sort_keys=False, allow_unicode=True))
    return path
