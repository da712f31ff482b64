"""The hypotheses of the plan's variants: the PID's structure (``pid_structure``), the grid's
connection (``grid_connection``, and the calibration of an uncertain grid) and the turbine's
head dependence (``turbine_characteristic``'s ``head_exponent``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from campaign.plan.schema import FrequencySweep
from campaign.simulator import simulate
from campaign.validation.diagnose import diagnose
from campaign.validation.hypotheses import BY_NAME, CALIBRATED, calibrated
from campaign.validation.replay import replay
from campaign.validation.validate import calibrate

EXAMPLE = Path(__file__).resolve().parents[2] / "plans" / "example.yaml"


class _Trace:
    def __init__(self, sim, seed, drop=()):
        rng = np.random.default_rng(seed)
        self.time_s = sim.time_s
        self.signals = {k: v + 2e-5 * rng.standard_normal(v.size) for k, v in sim.signals.items()
                        if k not in drop}


def _with(plan, section, **changes):
    return plan.model_copy(update={section: getattr(plan, section).model_copy(update=changes)})


# ----------------------------------------------------------------- pid_structure


def test_pid_structure_apply_writes_the_share(example_plan):
    h = BY_NAME["pid_structure"]
    assert [p.name for p in h.parameters] == ["derivative_on_frequency_share"]
    on = {v: h.apply(example_plan, {"derivative_on_frequency_share": v}).governor.derivative_on
          for v in (0.0, 0.3, 1.0)}
    assert on == {0.0: "error", 0.3: 0.3, 1.0: "frequency"}
    with pytest.raises(ValueError, match="derivative_on"):
        h.apply(example_plan, {"derivative_on_frequency_share": 1.5})


@pytest.fixture(scope="module")
def gate_step(example_plan):
    """Test #1 with gate feedback, 40 s, and a derivative strong enough (Kd 1.5 s, Td 0.6 s)
    for its structure to matter: at the example's Kd = 0.3 s it changes the PID output by
    0.13 % of its range, which the diagnosis calls within the noise (not material)."""
    plan = example_plan.model_copy(update={"tests": [
        example_plan.test(1).model_copy(update={"feedback": "gate", "duration_s": 40.0})]})
    return _with(plan, "governor", kd_s=1.5, derivative_filter_s=0.6)


def test_pid_structure_is_fitted_from_a_gate_feedback_step(gate_step):
    """The unit is the replay of the truth: the replay injects the recorded (sampled) step,
    whose derivative kick differs from the exact step's by more than this small effect (with
    the plan's own structure too: a step simulated exactly and replayed from its samples
    leaves an NRMSE of 0.004 on the PID output)."""
    truth = _with(gate_step, "governor", derivative_on="frequency")
    exact = _Trace(simulate(truth, 1), 3)
    traces = {1: _Trace(replay(truth, truth.test(1), exact), 3)}
    d = diagnose(gate_step, traces, [1], library=(BY_NAME["pid_structure"],), workers=1,
                 max_causes=1)
    assert list(d.causes) == ["pid_structure"]
    assert d.causes["pid_structure"]["derivative_on_frequency_share"] == pytest.approx(1.0,
                                                                                       abs=0.05)
    sims = {1: simulate(gate_step, 1)}
    text = BY_NAME["pid_structure"].evidence(gate_step, traces, sims, d.causes["pid_structure"],
                                             [1])
    assert "Test #1" in text and "droop feedback" in text


# ----------------------------------------------------------------- grid_connection


@pytest.fixture(scope="module")
def short_sweep(example_plan):
    """Test #2 as a 0.3-3 Hz sweep over 60 s (the electromechanical resonance, 1.3 Hz)."""
    t2 = example_plan.test(2).model_copy(update={
        "duration_s": 75.0, "disturbance": FrequencySweep(
            kind="frequency_sweep", start_hz=0.3, end_hz=3.0, crest_pu=0.005,
            sweep_duration_s=60.0)})
    return example_plan.model_copy(update={"tests": [t2]})


def test_grid_connection_is_fitted_from_the_sweeps_resonance(short_sweep):
    h = BY_NAME["grid_connection"]
    truth = h.apply(short_sweep, {"grid_reactance_pu": 0.45, "grid_damping_pu": 20.0})
    assert (truth.grid.reactance_pu, truth.grid.damping_pu) == (0.45, 20.0)
    # the example's bench records no flow (compared wherever it is recorded)
    traces = {2: _Trace(simulate(truth, 2), 4, drop=("flow",))}
    d = diagnose(short_sweep, traces, [2], library=(h,), workers=1, max_causes=1)
    assert list(d.causes) == ["grid_connection"]
    fitted = d.causes["grid_connection"]
    assert fitted["grid_reactance_pu"] == pytest.approx(0.45, rel=0.05)
    assert fitted["grid_damping_pu"] == pytest.approx(20.0, rel=0.25)
    text = h.evidence(short_sweep, traces, {2: simulate(short_sweep, 2)}, fitted, [2])
    assert text.startswith("The electric power resonates at") and "Test #2" in text


def test_the_calibration_fits_the_grid_only_when_it_is_uncertain(example_plan):
    assert calibrated(example_plan) == CALIBRATED
    uncertain = _with(example_plan, "grid", uncertain=True)
    assert calibrated(uncertain) == CALIBRATED + ("grid_reactance_pu", "grid_damping_pu")
    # a bench whose TU_pelec is the mechanical power does not see the grid
    assert calibrated(_with(uncertain, "grid", tu_pelec="mechanical")) == CALIBRATED


def test_calibrate_fits_an_uncertain_grid(short_sweep):
    plan = _with(short_sweep, "grid", uncertain=True)
    truth = _with(plan, "grid", reactance_pu=0.4)
    out = calibrate(plan, {2: _Trace(simulate(truth, 2), 5)}, [2])
    assert out["plan"]["grid_reactance_pu"] == 0.25
    assert out["fitted"]["grid_reactance_pu"] == pytest.approx(0.4, rel=0.05)


# ----------------------------------------------------------------- turbine_characteristic


def test_turbine_characteristic_has_a_head_exponent(example_plan):
    h = BY_NAME["turbine_characteristic"]
    assert [p.name for p in h.parameters] == ["power_gain", "head_exponent"]  # flow: not fitted
    assert h.start(example_plan)["head_exponent"] == 1.0
    plan = h.apply(example_plan, {"flow_gain": 1.0, "power_gain": 1.0, "head_exponent": 1.6})
    assert plan.unit.power_head_exponent == 1.6
    assert plan.unit.characteristics == example_plan.unit.characteristics
    # the two gains keep their meaning
    two = h.apply(example_plan, {"flow_gain": 1.05, "power_gain": 0.95})
    assert two.unit.power_head_exponent == 1.0
    assert two.unit.characteristics.polynomial.flow_vs_stroke == pytest.approx(
        [1.05 * c for c in example_plan.unit.characteristics.polynomial.flow_vs_stroke])


def test_the_head_exponent_shows_between_two_gross_heads(example_plan):
    """The same frequency step at 61 m and at 66 m: with alpha = 2 the power's change is
    (h66/h61)^(alpha - 1) larger at the higher head than the plan's model makes it."""
    h = BY_NAME["turbine_characteristic"]
    truth = h.apply(example_plan, {"flow_gain": 1.0, "power_gain": 1.0, "head_exponent": 2.0})
    ratios = []
    for gross in (61.0, 66.0):
        test = example_plan.test(1).model_copy(update={
            "feedback": "gate", "duration_s": 60.0,
            "operating_point": example_plan.test(1).operating_point.model_copy(
                update={"gross_head_m": gross})})
        changes = []
        for plan in (example_plan, truth):
            r = simulate(plan, test)
            changes.append(r["TU_pelec"][-1] - r["TU_pelec"][0])
        ratios.append(changes[1] / changes[0])
    assert ratios[1] > ratios[0] * 1.03


def test_the_written_plan_keeps_the_fitted_grid(example_plan, tmp_path):
    """--write-plan writes the grid's fitted values; a plan without a grid section gets one
    only when the grid was fitted."""
    from campaign.plan import load_plan
    from campaign.validation.validate import write_extended_plan

    text = EXAMPLE.read_text()
    no_grid = text.replace("grid:\n  reactance_pu: 0.25\n  damping_pu: 10.0\n", "")
    assert no_grid != text
    for name, body in (("with", text), ("without", no_grid)):
        original = tmp_path / f"{name}.yaml"
        original.write_text(body)
        plan = load_plan(original)
        for hypothesis, values in (("servo_dead_time", {"dead_time_s": 0.2}),
                                   ("grid_connection", {"grid_reactance_pu": 0.4,
                                                        "grid_damping_pu": 20.0})):
            extended = BY_NAME[hypothesis].apply(plan, values)
            out = tmp_path / f"{name}-{hypothesis}.yaml"
            write_extended_plan(original, extended, out)
            assert load_plan(out).model_dump() == extended.model_dump()
            grid = yaml.safe_load(out.read_text()).get("grid")
            if hypothesis == "grid_connection":
                assert grid == {"reactance_pu": 0.4, "damping_pu": 20.0}
            else:
                assert grid == (None if name == "without" else
                                {"reactance_pu": 0.25, "damping_pu": 10.0})
