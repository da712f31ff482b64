"""Operating records played back on the model: known answers on the independent plant.

One long CSV of the independent plant (:mod:`tests.plant`, nothing of ``campaign``) holds two
events, as a unit in service records them: a loading ramp of the stroke (the gate's
play-back) and minutes of a wandering grid frequency under the governor (the frequency's
play-back). Each test of the plan names its window of that one file. The nameplate plan
(the plant's own values) must then reproduce the power, the head and the flow within its
tolerance; with the plant's head loss three times the nameplate's the diagnosis must name
the head loss, at the plant's value.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from campaign.run_folder import open_run
from campaign.runner import run_plan
from campaign.validation.records import Validation
from campaign.validation.validate import validate_run
from tests.plant.campaign import MODEL_HEAD_LAW, plant_with
from tests.plant.plans import nameplate_plan
from tests.plant.unit import simulate

RATE_HZ = 10.0
GATE_EVENT_S = 200.0  # the file's first 200 s: the loading ramp; then the frequency's event
FREQ_EVENT_S = 300.0


def _frequency_pu(tau):
    """A grid's wandering frequency: slow sinusoids of a few mHz [pu]."""
    return (0.0012 * math.sin(2 * math.pi * tau / 97.0) + 0.0008 * math.sin(2 * math.pi * tau / 31.0)
            + 0.0004 * math.sin(2 * math.pi * tau / 11.0))


def _long_record(p, path, seed=7):
    """The plant's two events in one file on one time axis, with noise as a recorder has."""
    rng = np.random.default_rng(seed)
    ramp = simulate(p, mode="gate", drive=lambda tau: 0.3 * min(tau / 60.0, 1.0),
                    duration_s=GATE_EVENT_S, start_s=20.0, power_mw=40.0, sample_rate_hz=RATE_HZ)
    freq = simulate(p, mode="frequency", drive=_frequency_pu, duration_s=FREQ_EVENT_S,
                    start_s=20.0, power_mw=70.0, sample_rate_hz=RATE_HZ)
    n1 = ramp.time_s.size - 1  # the ramp's last sample is the frequency event's first
    cols = {"t_s": np.concatenate([ramp.time_s[:n1], GATE_EVENT_S + freq.time_s])}
    for name, key, noise in (("P_MW", "TU_pelec", 0.05), ("Gate_pct", "gate", 0.02),
                             ("Head_m", "head_m", 0.02), ("Q_m3s", "flow_m3s", 0.1),
                             ("F_Hz", "freq_dev", 0.0)):
        y = np.concatenate([ramp.signals[key][:n1], freq.signals[key]])
        if key == "gate":
            y = 100.0 * (y * p.stroke_span_mm + p.stroke_closed_mm - p.stroke_closed_mm) / p.stroke_span_mm
        if key == "freq_dev":
            y = p.rated_frequency_hz * (1.0 + y)  # the recorder's absolute frequency
        cols[name] = y + rng.normal(0.0, noise, y.size)
    names = list(cols)
    data = np.column_stack([cols[k] for k in names])
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.7g")
    return cols


def _plan(p, folder):
    plan = nameplate_plan(p)
    plan["simulation"] = {"step_s": 0.005, "sample_rate_hz": RATE_HZ}
    channels = {"TU_pelec": {"name": "P_MW", "unit": "MW"}, "gate": {"name": "Gate_pct", "unit": "%"},
                "head": {"name": "Head_m", "unit": "m"}, "flow": {"name": "Q_m3s", "unit": "m3/s"},
                "freq_dev": {"name": "F_Hz", "unit": "Hz"}}
    rec = {"file": "hour.csv", "time_channel": "t_s", "channels": channels}
    plan["tests"] = [
        {"number": 1, "title": "Loading ramp (gate play-back)", "mode": "open_loop",
         "operating_point": {"power_mw": 40}, "disturbance": {"kind": "playback", "target": "gate"},
         "start_s": 15, "duration_s": 180, "filter_cutoff_hz": 1.0,
         "recording": {**rec, "window_start_s": 5.0}},
        {"number": 2, "title": "Grid frequency (frequency play-back)", "mode": "open_loop",
         "operating_point": {"power_mw": 70}, "disturbance": {"kind": "playback", "target": "frequency"},
         "start_s": 15, "duration_s": 280, "filter_cutoff_hz": 1.0,
         "recording": {**rec, "window_start_s": GATE_EVENT_S + 5.0}},
    ]
    path = folder / "plan.yaml"
    path.write_text(yaml.safe_dump(plan, sort_keys=False))
    return path


@pytest.fixture(scope="module")
def control(tmp_path_factory):
    folder = tmp_path_factory.mktemp("playback")
    p = plant_with(MODEL_HEAD_LAW)
    cols = _long_record(p, folder / "hour.csv")
    run_plan(_plan(p, folder), out=folder / "run", source="bench")
    return folder, cols, _validation(folder / "run")


def _validation(run_dir) -> Validation:
    return Validation.model_validate(validate_run(run_dir))


def test_each_window_is_its_slice_of_one_file(control):
    folder, cols, _ = control
    run = open_run(folder / "run", results=False)
    for n, start in ((1, 5.0), (2, GATE_EVENT_S + 5.0)):
        tr = run.trace(n)
        want = np.interp(tr.time_s + start, cols["t_s"], cols["P_MW"]) / 95.0
        assert np.max(np.abs(tr.signals["TU_pelec"] - want)) < 1e-5
        assert run.entry(n)["recorded_rate_hz"] == pytest.approx(RATE_HZ)


def test_gate_playback_compares_power_head_and_flow_within_tolerance(control):
    *_, v = control
    judged = v.judgement[1]
    assert set(judged) == {"TU_pelec", "head", "flow"}  # the stroke is the input
    assert all(j.baseline.within for j in judged.values()), {
        s: j.baseline.failed for s, j in judged.items()}


def test_frequency_playback_drives_the_governor_within_tolerance(control):
    *_, v = control
    judged = v.judgement[2]
    assert {"gate", "pid_out"} - set(judged) == {"pid_out"}  # the PID output is not recorded
    assert judged["gate"].baseline.within, judged["gate"].baseline.failed
    assert judged["TU_pelec"].baseline.within, judged["TU_pelec"].baseline.failed
    # the gate follows the frequency: the recorded stroke moves by several of its noise
    run = open_run(control[0] / "run", results=False)
    assert np.ptp(run.trace(2).signals["gate"]) > 0.01


def test_control_names_no_cause(control):
    *_, v = control
    assert v.verdict == "adequate", (v.verdict, [c.name for c in v.causes])


def test_a_head_loss_the_nameplate_does_not_state_is_named(tmp_path):
    p = plant_with({**MODEL_HEAD_LAW, "head_loss_m": 6.0})
    _long_record(p, tmp_path / "hour.csv")
    # the engineer's plan states the nameplate's 2 m
    plan_path = _plan(plant_with(MODEL_HEAD_LAW), tmp_path)
    run_plan(plan_path, out=tmp_path / "run", source="bench")
    v = _validation(tmp_path / "run")
    names = [c.name for c in v.causes]
    assert names == ["head_loss"], (v.verdict, names)
    got = v.causes[0].parameters["head_loss_at_rated_flow_m"]
    assert got == pytest.approx(6.0, abs=0.6)


def test_a_filter_above_the_recordings_nyquist_frequency_is_refused(tmp_path):
    from campaign.validation.validate import ValidationError

    p = plant_with(MODEL_HEAD_LAW)
    _long_record(p, tmp_path / "hour.csv")
    plan_path = _plan(p, tmp_path)
    text = plan_path.read_text()
    plan_path.write_text(text.replace("tests:", "validation:\n  filter_hz: 6.0\ntests:", 1))
    run_plan(plan_path, out=tmp_path / "run", source="bench")
    with pytest.raises(ValidationError, match=r"validation.filter_hz 6 Hz is not below the "
                       r"Nyquist frequency of test #1's recording \(10 Hz -> fs/2 = 5 Hz\)"):
        validate_run(tmp_path / "run")


def test_a_playback_whose_target_is_not_recorded_is_refused(tmp_path):
    from campaign.errors import PlanError
    from campaign.plan import load_plan

    plan_path = _plan(plant_with(MODEL_HEAD_LAW), tmp_path)
    data = yaml.safe_load(plan_path.read_text())
    del data["tests"][0]["recording"]["channels"]["gate"]
    plan_path.write_text(yaml.safe_dump(data, sort_keys=False))
    with pytest.raises(PlanError, match=r"tests\[0\]\.recording\.channels: gate is not "
                       r"mapped; a play-back of the gate is driven by the recorded gate"):
        load_plan(plan_path)
