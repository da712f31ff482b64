"""Known answers of the extensions' step functions, called as plain Python (the compiled loop
runs the same source): the scalar states come in as a tuple and go out as the new tuple."""

import math

import numpy as np

from campaign.model.extensions import (
    backlash,
    elastic_water_column,
    frequency_transducer_lag,
    power_transducer_lag,
    surge_tank,
    tailwater_rise,
)
from campaign.model.extensions.elastic_water_column import (
    C_SEG,
    DT_C,
    DT_L,
    DT_L_FIRST,
    DT_SUB,
    L_FIRST,
    L_SEG,
    NSEG,
    PHI_SEG,
    SUB,
)
from campaign.model.extensions.surge_tank import CS, DT_CS, DT_TW, HG, ON, PHI_TUN, TW_TUN


def test_backlash_holds_its_output_inside_the_width():
    q = (0.01,)
    assert backlash.step(q, (0.5,), 0.001, 0.504) == ((0.5,), 0.5)  # inside: held
    s, seen = backlash.step(q, (0.5,), 0.001, 0.52)  # pushed: 0.52 - 0.005
    assert seen == s[0] and math.isclose(seen, 0.515, rel_tol=1e-15)
    assert backlash.step((0.0,), (0.5,), 0.001, 0.52) == ((0.52,), 0.52)
    assert backlash.active(q) and not backlash.active((0.0,))


def test_transducer_lags_advance_their_output_and_are_off_at_a_gain_of_1():
    for ext in (power_transducer_lag, frequency_transducer_lag):
        s, y = ext.step((0.25,), (1.0,), 0.001, 2.0)
        assert s == (1.25,) and y == 1.25
        assert ext.step((1.0,), (1.0,), 0.001, 2.0) == ((2.0,), 2.0)  # no lag: the input
        assert ext.active((0.25,)) and not ext.active((1.0,))


def test_surge_tank_gives_its_level_and_advances_flow_and_level():
    q = [0.0] * 7
    q[ON], q[TW_TUN], q[PHI_TUN], q[CS], q[HG] = 1.0, 2.0, 0.01, 100.0, 1.1
    q[DT_TW], q[DT_CS] = 0.001 / 2.0, 0.001 / 100.0
    q = tuple(q)
    s = (0.8, 1.09)
    assert surge_tank.step(q, s, 0.001, 1.1) == (s, 1.09)
    q_tun, level = surge_tank.advance(q, s, 0.001, 0.7, 0.7)
    assert math.isclose(q_tun, 0.8 + 0.001 / 2.0 * (1.1 - 1.09 - 0.01 * 0.64), rel_tol=1e-15)
    assert math.isclose(level, 1.09 + 0.001 / 100.0 * (q_tun - 0.7), rel_tol=1e-15)
    off = (0.0,) + q[1:]
    assert surge_tank.step(off, s, 0.001, 1.1) == (s, 1.1)
    assert surge_tank.advance(off, s, 0.001, 0.7, 0.7) == s


def test_tailwater_rise_lowers_the_head_and_lags_the_flow():
    q = (0.2, 0.5, 0.8)  # rise per flow, lag gain, steady flow
    assert tailwater_rise.step(q, (0.01,), 0.001, 1.0) == ((0.01,), 0.99)
    (rise,) = tailwater_rise.advance(q, (0.01,), 0.001, 0.9, 0.9)
    assert math.isclose(rise, 0.01 + 0.5 * (0.2 * 0.1 - 0.01), rel_tol=1e-12)
    assert tailwater_rise.advance((0.0, 0.5, 0.8), (0.0,), 0.001, 0.9, 0.9) == (0.0,)


def _two_pass_advance(q, s, dt, h_in, qg):
    """The elastic column's step written plainly (every flow, then every head, dividing by
    the inertias and storages): the reference."""
    s = np.array(s)
    n = int(q[NSEG])
    for i in range(n):
        hu = h_in if i == 0 else s[n + i - 1]
        inertia = q[L_FIRST] if i == 0 else q[L_SEG]  # the first with the rigid intake's
        s[i] += dt / inertia * (hu - s[n + i] - q[PHI_SEG] * s[i] * abs(s[i]))
    for i in range(n - 1):
        s[n + i] += dt / q[C_SEG] * (s[i] - s[i + 1])
    hl = max(s[2 * n - 1], 1e-9)
    fh = (s[n - 1] - qg * np.sqrt(hl)) / (0.5 * q[C_SEG])
    dfh = -qg / (2.0 * np.sqrt(hl) * 0.5 * q[C_SEG])
    s[2 * n - 1] = hl + dt * fh / (1.0 - dt * dfh)
    return s


def test_elastic_column_step_is_the_reference_two_pass_step_to_the_bit():
    # ..., dt / L, dt / C, the first segment's L (with a rigid intake's 0.1) and dt / it, one
    # sub-step of dt
    q = (1.0, 4.0, 0.3, 0.02, 0.001, 0.001 / 0.3, 0.001 / 0.02, 0.4, 0.001 / 0.4, 1.0, 0.001)
    rng = np.random.default_rng(3)
    s = np.concatenate([0.8 + 0.01 * rng.standard_normal(4), 1.0 + 0.01 * rng.standard_normal(4)])
    want = _two_pass_advance(q, s, 0.001, 1.02, 0.85)
    got = s.copy()
    q_in = elastic_water_column.advance(q, got, 0.001, 1.02, 0.85)
    assert np.array_equal(got, want) and q_in == want[0]
    head, flow = elastic_water_column.output(q, got, 0.85)
    assert head == want[7] and flow == 0.85 * np.sqrt(want[7])


def test_a_short_penstock_is_sub_stepped_to_hold_its_segments():
    from campaign.model.extensions.elastic_water_column import finest_segments, substeps

    # at least 6 segments; each segment's travel time holds 5 sub-steps
    assert finest_segments(0.1, 0.005) == 6 and substeps(0.1, 6, 0.005) == 2
    assert finest_segments(0.05, 0.005) == 6 and substeps(0.05, 6, 0.005) == 3
    # a step fine enough: as many segments as hold 5 steps (up to 10), no sub-steps
    assert finest_segments(0.3, 0.005) == 10 and substeps(0.3, 10, 0.005) == 1
    assert finest_segments(0.05, 0.001) == 10 and substeps(0.05, 10, 0.001) == 1


def test_a_sub_stepped_column_is_the_column_at_the_finer_step():
    """Two sub-steps of 0.5 ms are two steps of 0.5 ms: the same state to the bit."""
    n, dt = 4, 0.001
    base = [1.0, n, 0.3, 0.02, 0.001, 0.0, 0.0, 0.35, 0.0, 1.0, 0.0]

    def q(step, m):
        v = list(base)
        v[DT_L], v[DT_C], v[DT_L_FIRST] = step / v[L_SEG], step / v[C_SEG], step / v[L_FIRST]
        v[SUB], v[DT_SUB] = m, step
        return tuple(v)

    s0 = np.array([0.8] * n + [1.0, 0.99, 0.98, 0.97])
    assert elastic_water_column.sub_stepped(q(dt / 2, 2))
    assert not elastic_water_column.sub_stepped(q(dt, 1))
    once = s0.copy()
    elastic_water_column.advance_sub_steps(q(dt / 2, 2), once, dt, 1.01, 0.8)
    twice = s0.copy()
    for _ in range(2):
        elastic_water_column.advance(q(dt / 2, 1), twice, dt / 2, 1.01, 0.8)
    assert np.array_equal(once, twice)
