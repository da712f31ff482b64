"""Model extensions (plan ``extensions``): off equals the baseline, on changes the traces,
and the elastic water column and the surge tank oscillate at their analytic frequencies."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from campaign.model.extensions import REGISTRY
from campaign.model.hydraulics import elastic_first_resonance_hz, surge_tank_period_s
from campaign.plan.schema import (
    ElasticWaterColumn,
    GateRamp,
    OperatingPoint,
    SurgeTank,
)
from campaign.simulator import simulate

DURATION_S = 60.0  # of Test #1 (step at 10 s): the transient and most of the settling


def _with(plan, **extensions):
    return plan.model_copy(update={"extensions": plan.extensions.model_copy(update=extensions)})


def _zero_crossings(t, x):
    """Times where x changes sign, linearly interpolated."""
    i = np.nonzero(np.signbit(x[1:]) != np.signbit(x[:-1]))[0]
    return t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])


@pytest.fixture(scope="module")
def baseline(example_plan):
    return simulate(example_plan, 1, duration_s=DURATION_S)


# from the registry: every extension's neutral value (an absent section is the baseline
# itself) and its "on" value
NEUTRAL = {e.key: {e.key: e.neutral} for e in REGISTRY if e.neutral is not None}
ON = {e.key: {e.key: e.on} for e in REGISTRY}


def test_example_plan_has_every_extension_off(example_plan):
    for e in REGISTRY:
        assert not e.is_on(getattr(example_plan.extensions, e.key)), e.key


@pytest.mark.parametrize("name", list(NEUTRAL))
def test_extension_at_neutral_value_equals_baseline(example_plan, baseline, name):
    r = simulate(_with(example_plan, **NEUTRAL[name]), 1, duration_s=DURATION_S)
    for s, trace in baseline.signals.items():
        assert_allclose(r[s], trace, rtol=1e-12, atol=1e-12, err_msg=s)


@pytest.mark.parametrize("name", list(ON))
def test_extension_on_changes_the_traces(example_plan, baseline, name):
    r = simulate(_with(example_plan, **ON[name]), 1, duration_s=DURATION_S)
    before = r.time_s < r.start_s
    # the initial steady state is unchanged and steady
    for s in ("gate", "TU_pelec", "head", "flow"):
        assert np.ptp(r[s][before]) < 1e-10, s
        assert_allclose(r[s][0], baseline[s][0], rtol=1e-9)
    diff = np.max(np.abs(r["TU_pelec"] - baseline["TU_pelec"]))
    assert diff > 1e-3, diff  # the step changes TU_pelec by 0.1 pu


def test_short_elastic_column_approaches_the_rigid_one(example_plan, baseline):
    # Te = 0.02 s in 2 segments of 10 steps (the plan allows >= 5): nearly incompressible
    r = simulate(
        _with(example_plan,
              elastic_water_column=ElasticWaterColumn(wave_travel_time_s=0.02, segments=2)),
        1, duration_s=DURATION_S,
    )
    p, p0 = r["TU_pelec"], baseline["TU_pelec"]
    swing = np.ptp(p0)  # 0.091 pu in the first 60 s: from the dip to the top
    assert 0 < np.max(np.abs(p - p0)) < 0.05 * swing  # measured 2.7e-4 pu, 0.3 % of the swing
    assert_allclose(p[-1], p0[-1], atol=1e-4)


def _first_resonance_hz(example_plan, rigid_share):
    """The measured first resonance of the head after a small gate ramp (see below)."""
    te = 0.25
    unit = example_plan.unit.model_copy(
        update={"water_starting_time_s": 0.5, "head_loss_at_rated_flow_m": 0.01}
    )
    sim = example_plan.simulation.model_copy(update={"sample_rate_hz": 1000.0})
    plan = _with(
        example_plan.model_copy(update={"unit": unit, "simulation": sim}),
        elastic_water_column=ElasticWaterColumn(wave_travel_time_s=te, segments=10,
                                                rigid_share=rigid_share),
    )
    ramp_s = 1.0 / 3.0
    test = example_plan.test(12).model_copy(update={
        "operating_point": OperatingPoint(stroke_pct=30.0),
        "disturbance": GateRamp(kind="gate_ramp", rate_pu_per_s=0.002 / ramp_s,
                                ramp_duration_s=ramp_s),
        "start_s": 0.5, "duration_s": 8.0,
    })
    r = simulate(plan, test)
    assert 2 * r.initial.head_pu / r.initial.flow_pu > 4 * unit.tw_s / te  # nearly closed
    h = r["head"]
    after = r.time_s > test.start_s + ramp_s + 0.05
    tc = _zero_crossings(r.time_s[after], h[after] - h[-1])
    assert len(tc) >= 9
    period = (tc[8] - tc[0]) / 4.0
    return 1.0 / period


def test_elastic_first_resonance_is_quarter_wave(example_plan):
    """First resonance of an elastic penstock, Te = 0.25 s: 1/(4 Te) = 1 Hz.

    With the reservoir at one end (head held) and the turbine nearly closed at the other, the
    penstock's modes are at tanh(s Te) = -Zt/Zw, with the turbine's impedance Zt = 2 h0/q0 and
    the line's Zw = Tw/Te. When Zt > Zw the roots are s Te = -acoth(Zt/Zw) + j pi/2 (+ k pi): an
    oscillation at exactly 1/(4 Te), damped by the turbine. We take Tw = 0.5 s (Zw = 2) and a
    low stroke, 30 % (q0 = 0.24, Zt = 8.5), so the oscillation decays slowly (~0.5 per cycle).
    A 0.002 pu gate-control ramp over 1/3 s (its spectrum is zero at 3 Hz, the second mode)
    starts it; we time the zero crossings of the head about its final value over 4 periods
    (full periods: crossing 2k to 0, so that an offset error cancels).
    """
    f = _first_resonance_hz(example_plan, rigid_share=0.0)
    assert_allclose(f, elastic_first_resonance_hz(0.25), rtol=0.05)
    assert_allclose(f, 1.0, rtol=0.01)  # measured 1.0012 Hz (+0.12 %, 10 lumped segments)


def test_a_rigid_intake_lowers_the_first_resonance(example_plan):
    """The example's conduits: an intake (L/A 0.5) before the penstock (L/A 4.675), so 9.7 %
    of Tw stays rigid by default, r = 0.107 of the penstock's; cot x = r x gives x = 1.420,
    0.904 of the quarter wave (:func:`~campaign.model.hydraulics.elastic_first_resonance_hz`).
    """
    share = 0.5 / (0.5 + 180 / 38.5)
    f = _first_resonance_hz(example_plan, rigid_share=None)  # from the plan's conduits
    expected = elastic_first_resonance_hz(0.25, share / (1 - share))
    assert_allclose(expected, 0.904, atol=1e-3)
    assert_allclose(f, expected, rtol=0.01)  # measured 0.905 Hz
    assert _first_resonance_hz(example_plan, rigid_share=share) == f


def test_surge_tank_period(example_plan):
    """Mass oscillation between the tunnel and the surge chamber: 2 pi sqrt(L As / (g At)).

    Tunnel 2000 m x 50 m2, chamber 300 m2: 219.75 s. A 0.01 pu gate-control ramp over 1 s
    with little friction (0.01 m of head loss, none in the tunnel) and 900 s at 10 Hz. The
    turbine's damping (dq/dh = q0/(2 h0) against Cs = 106 s, zeta ~ 0.06) shifts the period by
    only ~0.2 %. Period from the zero crossings of the net head about the mean of its last two
    periods, over full periods (crossing 2k to 0).
    """
    unit = example_plan.unit.model_copy(update={"head_loss_at_rated_flow_m": 0.01})
    sim = example_plan.simulation.model_copy(update={"sample_rate_hz": 10.0})
    tank = SurgeTank(tunnel_length_m=2000, tunnel_area_m2=50, tank_area_m2=300)
    plan = _with(example_plan.model_copy(update={"unit": unit, "simulation": sim}),
                 surge_tank=tank)
    test = example_plan.test(12).model_copy(update={
        "disturbance": GateRamp(kind="gate_ramp", rate_pu_per_s=0.01, ramp_duration_s=1.0),
        "start_s": 10.0, "duration_s": 900.0,
    })
    r = simulate(plan, test)
    expected = surge_tank_period_s(2000, 50, 300)
    assert_allclose(expected, 219.75, atol=0.01)
    for name in ("head", "flow"):
        x = r[name]
        late = r.time_s > r.time_s[-1] - 2 * expected
        m = r.time_s > 30.0
        tc = _zero_crossings(r.time_s[m], x[m] - x[late].mean())
        assert len(tc) >= 7, name
        k = (len(tc) - 1) // 2
        period = (tc[2 * k] - tc[0]) / k
        assert_allclose(period, expected, rtol=0.05, err_msg=name)
        assert_allclose(period, expected, rtol=0.005, err_msg=name)  # measured -0.18 %
