"""The standard models against their published block diagrams and against the plan's own
model where both must agree (:mod:`campaign.export.kernel`, :mod:`campaign.export.simulate`)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from campaign.export.models import HYGOV, WPIDHY
from campaign.export.simulate import governor_response, simulate_standard
from campaign.simulator import simulate
from export.cases import ideal_hygov, plan_from, plan_pid_as_wpidhy


def wpidhy(**change):
    v = {"TREG": 0.0, "REG": 0.0, "KP": 0.4, "KI": 0.05, "KD": 2.0, "TA": 0.1, "TB": 0.2,
         "VELMX": 5.0, "VELMN": -5.0, "GATMX": 1.2, "GATMN": -0.2, "TW": 1.5, "PMAX": 2.0,
         "PMIN": -1.0, "D": 0.0, "G0": 0.0, "G1": 0.3, "P1": 0.25, "G2": 0.6, "P2": 0.55,
         "P3": 0.95}
    v.update(change)
    return np.array([v[p.name] for p in WPIDHY.params])


def test_wpidhy_follows_its_block_diagram():
    """A speed step through REG = 0: the gate is (Kp + Ki/s + Kd s)/(1 + s Ta)^2/(1 + s Tb)/s
    of the negative speed, the power the segment's slope times (1 - Tw s)/(1 + Tw s/2) of
    the gate (PSS/E's WPIDHY, as PowerSimulationsDynamics.jl implements its diagram)."""
    v = wpidhy()
    t = np.arange(0.0, 30.0, 0.01)
    dw = np.where(t >= 1.0, -0.002, 0.0)
    g0 = 0.8  # on the third segment: slope (0.95 - 0.55)/(1 - 0.6) = 1
    p0 = 0.55 + (g0 - 0.6) * 1.0
    out = governor_response(WPIDHY, v, t, dw, p0, step_s=0.0005)
    kp, ki, kd, ta, tb, tw = 0.4, 0.05, 2.0, 0.1, 0.2, 1.5
    num = [kd, kp, ki]
    den = np.polymul(np.polymul([ta * ta, 2 * ta, 1.0], [tb, 1.0]), [1.0, 0.0, 0.0])
    _, gate, _ = signal.lsim((num, den), -dw, t)
    np.testing.assert_allclose(out["gate_pu"] - g0, gate, atol=2e-5)
    _, power, _ = signal.lsim(([-tw, 1.0], [0.5 * tw, 1.0]), gate, t)
    np.testing.assert_allclose(out["pmec_pu"] - p0, power, atol=5e-5)
    assert out["gate_pu"][-1] - g0 > 0.01  # the step moved it (an integrating PID)


def test_wpidhy_limits_and_gate_power_curve():
    """The velocity limit bounds the gate's speed, the gate's stops its travel, and the
    three segments give the power in steady state."""
    v = wpidhy(VELMX=0.05, VELMN=-0.02, GATMX=0.9, TW=0.5)
    t = np.arange(0.0, 40.0, 0.01)
    out = governor_response(WPIDHY, v, t, np.where(t >= 1.0, -0.05, 0.0), 0.75)
    speed = np.diff(out["gate_pu"]) / 0.01
    assert speed.max() == pytest.approx(0.05, rel=1e-6)
    assert out["gate_pu"].max() == pytest.approx(0.9)
    assert out["pmec_pu"][-1] == pytest.approx(0.55 + (0.9 - 0.6) * 1.0, abs=1e-6)
    down = governor_response(WPIDHY, v, t, np.where(t >= 1.0, 0.05, 0.0), 0.75)
    assert np.diff(down["gate_pu"]).min() / 0.01 == pytest.approx(-0.02, rel=1e-6)


def test_hygov_steady_state_and_velocity_limit():
    """HYGOV: g0 = P0/At + qNL at head 1; a speed step -dw settles the desired gate at
    dw/R more; VELM bounds the desired gate's speed."""
    values = {"R": 0.05, "r": 0.4, "Tr": 5.0, "Tf": 0.05, "Tg": 0.2, "VELM": 0.01,
              "GMAX": 1.0, "GMIN": 0.0, "TW": 1.5, "At": 1.2, "Dturb": 0.0, "qNL": 0.1}
    v = np.array([values[p.name] for p in HYGOV.params])
    t = np.arange(0.0, 500.0, 0.01)  # the droop's time constant r Tr / R = 40 s
    out = governor_response(HYGOV, v, t, np.where(t >= 1.0, -0.002, 0.0), 0.6)
    g0 = 0.6 / 1.2 + 0.1
    assert out["gate_pu"][0] == pytest.approx(g0)
    assert out["desired_gate_pu"][-1] - g0 == pytest.approx(0.002 / 0.05, rel=1e-3)
    assert out["pmec_pu"][-1] == pytest.approx(1.2 * (g0 + 0.04 - 0.1), rel=1e-3)
    rate = np.diff(out["desired_gate_pu"]) / 0.01
    assert rate.max() == pytest.approx(0.01, rel=1e-6)


@pytest.fixture(scope="module")
def pid_plan():
    return plan_from(plan_pid_as_wpidhy, numbers=(1,), duration_s=60.0)


def test_wpidhy_equals_the_plans_pid_where_both_must(pid_plan):
    """Known answer: the plan's PI with the droop on the power (kd 0), a servomotor that
    follows and the ideal turbine, against WPIDHY with KD = kp, KP = ki, KI = 0, REG = the
    droop, TREG = the power transducer, TW = Tw, a straight gate-power curve of unit slope
    and short lags (10 ms: ten steps, or the discrete derivative is not WPIDHY's): a
    frequency step gives the same changes of the gate and the power within 1.5e-3 pu from
    0.2 s after it (before, the plan's one 10 ms servo lag and WPIDHY's three differ by a
    few 1e-3 pu); the levels differ: the plan's linear turbine has no gate-power curve."""
    plan = pid_plan
    test = plan.test(1)
    ref = simulate(plan, test)
    v = wpidhy(TREG=0.5, REG=0.05, KP=0.4, KI=0.0, KD=2.0, TA=0.01, TB=0.01,
               TW=plan.unit.tw_s, G0=0.0, G1=1 / 3, P1=1 / 3, G2=2 / 3, P2=2 / 3, P3=1.0,
               GATMX=1.0, GATMN=0.0, PMAX=2.0, PMIN=-1.0)
    std = simulate_standard(WPIDHY, v, plan, test, ref)
    after = ref.time_s >= test.start_s
    for sig in ("gate", "TU_pelec"):
        change = np.ptp(ref.signals[sig][after])
        assert change > 0.05, sig
        mine = std.signals[sig] - std.signals[sig][0]
        theirs = ref.signals[sig] - ref.signals[sig][0]
        late = ref.time_s >= test.start_s + 0.2
        assert np.max(np.abs(mine - theirs)[late]) < 1.5e-3, sig
        assert np.max(np.abs(mine - theirs)) < 6e-3, sig


def test_hygov_equals_the_plans_ideal_hygov():
    """Known answer: on a plan that is an ideal HYGOV, the HYGOV with the plan's values
    gives the same desired gate, gate, power and frequency in open and closed loop within
    1e-3 pu from 50 ms after the disturbance (HYGOV's 5 ms filter Tf delays the PI's jump,
    which the plan takes unfiltered)."""
    plan = plan_from(ideal_hygov, numbers=(1, 4), duration_s=60.0)
    from campaign.export.mapping import start_values

    v = start_values(HYGOV, plan, [1, 4])
    v[HYGOV.index("Tf")] = 0.005  # the plan's frequency goes in unfiltered
    for n in (1, 4):
        ref = simulate(plan, plan.test(n))
        std = simulate_standard(HYGOV, v, plan, plan.test(n), ref)
        late = (ref.time_s < plan.test(n).start_s) | (ref.time_s > plan.test(n).start_s + 0.05)
        for sig in ("pid_out", "gate", "TU_pelec", "freq_dev"):
            assert np.ptp(ref.signals[sig]) > 0.004, (n, sig)
            error = np.abs(std.signals[sig] - ref.signals[sig])
            assert np.max(error[late]) < 1e-3, (n, sig)
