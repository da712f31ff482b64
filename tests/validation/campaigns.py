"""Bench campaigns with a hidden effect, written to files as the bench would record them.

:func:`bench_plan_file` copies ``plans/example.yaml`` into a folder. The copy is shortened so
that the validation tests stay fast, and it gets the further tests some effects need, each with
a ``recording`` entry that maps the bench's channels like Tests #1-#3 do.
:func:`bench_campaign` writes the recordings of the chosen tests (noise, offsets, the bench's
channel names and units), with the unit played by the plan with the hidden effect switched on.
It then runs the plan on those files (``source='bench'``) and validates the run. Every step
goes through files.
"""

from __future__ import annotations

import copy
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from campaign.bench.synthetic import write_recording
from campaign.plan import load_plan
from campaign.plan.schema import Plan
from campaign.runner import run_plan
from campaign.validation.hypotheses import BY_NAME
from campaign.validation.validate import validate_run

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "plans" / "example.yaml"

BASE_TESTS = (1, 2, 3, 4)
"""The example's Tests #1-#4 (CSV, CSV, CSV, COMTRADE), shortened; every case records them."""

SHORTENED = {
    # after the disturbance: 120 s step; a 200 s sweep over 0.02-3 Hz; 120 s sinus; 60 s load step
    1: {"duration_s": 130},
    2: {"duration_s": 215,
        "disturbance": {"kind": "frequency_sweep", "start_hz": 0.02, "end_hz": 3.0,
                        "crest_pu": 0.005, "sweep_duration_s": 200}},
    3: {"duration_s": 130},
    4: {"duration_s": 65},
}

STEP_S = 0.005
"""The simulator's step in the copy [s]. The example uses 1 ms; a diagnosis costs about half
as much at 5 ms. The unit and the model share the step, so the recordings stay consistent."""


def _step(number, title, amplitude_pu, feedback, duration_s, power_mw=75.0) -> dict:
    return {"number": number, "title": title, "mode": "open_loop", "feedback": feedback,
            "operating_point": {"power_mw": power_mw},
            "disturbance": {"kind": "frequency_step", "amplitude_pu": amplitude_pu},
            "start_s": 10, "duration_s": duration_s}


ADDED_TESTS = (
    # the +/-0.001 pu steps beside the 0.005 pu ones (the frequency dead band)
    _step(21, "Positive frequency step +0.001 pu, power feedback", 0.001, "power", 70),
    _step(22, "Negative frequency step -0.001 pu, power feedback", -0.001, "power", 70),
    # the PID output jumps by 0.02 pu and the gate travels 0.2 pu: the servo's rate limits
    _step(23, "Large negative frequency step -0.01 pu, gate feedback", -0.01, "gate", 50,
          power_mw=60.0),
    _step(24, "Large positive frequency step +0.01 pu, gate feedback", 0.01, "gate", 50,
          power_mw=85.0),
    # a fast gate movement without the governor (the water starting time)
    {"number": 25, "title": "Opening gate-control ramp 0.05 pu/s", "mode": "open_loop",
     "operating_point": {"power_mw": 75.0},
     "disturbance": {"kind": "gate_ramp", "rate_pu_per_s": 0.05, "ramp_duration_s": 2},
     "start_s": 10, "duration_s": 40},
    # several minutes with the gate held (the surge tank, the tailwater level)
    _step(26, "Long negative frequency step -0.005 pu, gate feedback", -0.005, "gate", 310),
    # a slow loading ramp with the net head and the flow recorded (the head loss)
    {"number": 27, "title": "Slow opening gate-control ramp 0.01 pu/s, head and flow recorded",
     "mode": "open_loop", "operating_point": {"power_mw": 40.0},
     "disturbance": {"kind": "gate_ramp", "rate_pu_per_s": 0.01, "ramp_duration_s": 40},
     "start_s": 10, "duration_s": 90,
     "channels": {"head": {"name": "Net_head", "unit": "m"},
                  "flow": {"name": "Flow", "unit": "m3/s"}}},
)
"""Tests added to the copy for the effects that Tests #1-#4 show too faintly."""


def bench_plan_file(folder: Path, step_s: float = STEP_S, sections: dict | None = None) -> Path:
    """Write the shortened example plan, with :data:`ADDED_TESTS`, as ``folder/plan.yaml``.

    ``sections`` maps a plan section to keys changed in it (a unit tuned otherwise than the
    example, in the plan and in the unit alike)."""
    data = yaml.safe_load(EXAMPLE.read_text())
    data["simulation"]["step_s"] = step_s
    for section, changes in (sections or {}).items():
        data[section].update(copy.deepcopy(changes))
    tests = {t["number"]: t for t in data["tests"]}
    for number, update in SHORTENED.items():
        tests[number].update(copy.deepcopy(update))
    open_loop_channels = tests[1]["recording"]["channels"]
    for added in ADDED_TESTS:
        t = copy.deepcopy(added)
        more = t.pop("channels", {})
        t["recording"] = {"file": f"bench/test{t['number']}.csv", "time_channel": "Time",
                          "channels": {**copy.deepcopy(open_loop_channels), **more}}
        tests[t["number"]] = t
    data["tests"] = list(tests.values())
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "plan.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    return path


def with_effects(plan: Plan, effects: dict) -> Plan:
    """The plan with the hypotheses ``effects`` (name -> parameter values) switched on."""
    for name, values in effects.items():
        plan = BY_NAME[name].apply(plan, values)
    return plan


@dataclass
class Campaign:
    """A bench campaign written to files, its run and its validation."""

    folder: Path
    plan_path: Path
    plan: Plan
    truth: Plan
    run_dir: Path
    tests: list
    validation: dict
    extended_plan: Path
    timings: dict = field(default_factory=dict)


TIMINGS: dict = {}
"""Campaign label -> seconds spent writing, running and validating (for the summary)."""

RECOVERED: list = []
"""(case, hypothesis.parameter, hidden, recovered) of the plant's hidden-effect cases (for the
summary table, the one README gives)."""


def bench_campaign(folder: Path, effects: dict | None = None, tests=BASE_TESTS, *,
                   truth=None, seed: int = 1000, workers: int = 2,
                   label: str | None = None, sections: dict | None = None) -> Campaign:
    """Write the recordings of ``tests`` with the hidden ``effects``, run the plan, validate.

    Parameters
    ----------
    folder : Path
        Folder to create the plan copy, its recordings and the run folder in.
    effects : dict, optional
        Hypothesis name -> parameter values: what the unit does that the plan's model does not.
    tests : sequence of int
        The tests recorded, run and validated.
    truth : callable(Plan) -> Plan, optional
        Makes the plan that plays the unit from the plan copy (an effect outside the library);
        ``effects`` switched on in the plan copy if absent.
    seed : int
        Test #N's noise has the seed ``seed + N``: the same noise in every case.
    sections : dict, optional
        Plan section -> keys changed in the plan copy (see :func:`bench_plan_file`).
    """
    folder = Path(folder)
    t0 = time.perf_counter()
    plan_path = bench_plan_file(folder, sections=sections)
    plan = load_plan(plan_path)
    unit = truth(plan) if truth is not None else with_effects(plan, effects or {})
    for n in tests:
        write_recording(plan, plan.test(n), folder, truth=unit, seed=seed + n)
    t1 = time.perf_counter()
    run_dir = folder / "run"
    run_plan(plan_path, run_dir, source="bench", tests=list(tests))
    t2 = time.perf_counter()
    extended = folder / "extended.yaml"
    result = validate_run(run_dir, write_plan=extended, workers=workers)
    t3 = time.perf_counter()
    timings = {"write_s": t1 - t0, "run_s": t2 - t1, "validate_s": t3 - t2}
    TIMINGS[label or folder.name] = timings
    return Campaign(folder, plan_path, plan, unit, run_dir, list(tests), result, extended,
                    timings)
