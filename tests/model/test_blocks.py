"""Nonlinear and dynamic blocks (campaign.model.blocks) on small hand-computed cases."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from campaign.model.blocks import (
    backlash,
    dead_band,
    delay_line,
    lag_gain,
    lag_step,
    rate_limit,
    saturation,
)


@pytest.mark.parametrize(
    ("x", "expected"), [(-2.0, -1.0), (-1.0, -1.0), (0.3, 0.3), (0.5, 0.5), (0.7, 0.5)]
)
def test_saturation(x, expected):
    assert saturation(x, -1.0, 0.5) == expected


@pytest.mark.parametrize(
    ("x", "expected"),
    [(0.0, 0.0), (0.0015, 0.0), (-0.002, 0.0), (0.003, 0.001), (-0.0035, -0.0015)],
)
def test_dead_band_is_continuous_with_unit_slope_outside(x, expected):
    # half width 0.002: zero inside, x -/+ 0.002 outside (no jump at the edges)
    assert_allclose(dead_band(x, 0.002), expected, atol=1e-15)


def test_dead_band_zero_width_is_identity():
    assert dead_band(-0.0042, 0.0) == -0.0042


def test_backlash_sequence():
    # total width 0.2: the output moves only when the input pushes it by more than 0.1
    width = 0.2
    inputs = [0.0, 0.05, 0.1, 0.3, 0.25, 0.2, 0.1, 0.15]
    expected = [0.0, 0.0, 0.0, 0.2, 0.2, 0.2, 0.2, 0.2]
    # 0.3 pushes the output to 0.3 - 0.1; going down, 0.1 reaches 0.1 + 0.1 = 0.2: no motion yet
    y = 0.0
    out = []
    for x in inputs:
        y = backlash(x, y, width)
        out.append(y)
    assert_allclose(out, expected, atol=1e-15)
    # further down, the output follows at x + 0.1
    assert_allclose(backlash(-0.05, 0.2, width), 0.05, atol=1e-15)


def test_backlash_zero_width_follows_input():
    assert backlash(0.37, 0.1, 0.0) == 0.37


@pytest.mark.parametrize(
    ("target", "y_prev", "expected"),
    [
        (1.0, 0.5, 0.5 + 0.1 * 0.01),  # opening limited to 0.1 pu/s x 10 ms
        (0.0, 0.5, 0.5 - 0.125 * 0.01),  # closing limited to 0.125 pu/s
        (0.5005, 0.5, 0.5005),  # small move passes
        (0.4990, 0.5, 0.4990),
    ],
)
def test_rate_limit(target, y_prev, expected):
    assert_allclose(rate_limit(target, y_prev, 0.1, 0.125, 0.01), expected, rtol=1e-15)


def test_lag_gain_values():
    assert_allclose(lag_gain(0.001, 0.02), 1.0 - math.exp(-0.05), rtol=1e-15)
    assert lag_gain(0.001, 0.0) == 1.0
    assert lag_step(0.3, 0.8, 1.0) == 0.8


def test_lag_step_is_exact_for_held_input():
    # first-order lag 1/(1 + T s) from 0 with a unit step: y(n dt) = 1 - exp(-n dt / T)
    dt, tc = 0.01, 0.3
    a = lag_gain(dt, tc)
    y = 0.0
    out = []
    for _ in range(200):
        y = lag_step(y, 1.0, a)
        out.append(y)
    n = np.arange(1, 201)
    assert_allclose(out, 1.0 - np.exp(-n * dt / tc), rtol=1e-12, atol=1e-15)


def _run_delay(delay_steps, values, n_buffer):
    buf = np.zeros(n_buffer)
    out = []
    widx = 0
    for v in values:
        out.append(delay_line(buf, widx, float(v), delay_steps))
        widx = (widx + 1) % n_buffer
    return np.array(out)


def test_delay_line_integer_delay():
    x = np.arange(1.0, 11.0)
    out = _run_delay(2.0, x, 5)
    expected = np.concatenate([[0.0, 0.0], x[:-2]])  # the buffer starts at 0
    assert_allclose(out, expected, atol=0)


def test_delay_line_fractional_delay_interpolates():
    # on a ramp x_k = k linear interpolation is exact: the output is k - 1.25
    k = np.arange(0.0, 20.0)
    out = _run_delay(1.25, k, 4)
    assert_allclose(out[3:], k[3:] - 1.25, rtol=0, atol=1e-12)
    # on a step from 0 to 1 at k = 5 the output is 0, then 0.75 (one step later), then 1
    step = (k >= 5).astype(float)
    out = _run_delay(1.25, step, 4)
    assert_allclose(out[4:9], [0.0, 0.0, 0.75, 1.0, 1.0], atol=1e-15)


def test_delay_line_zero_delay_passes_through():
    out = _run_delay(0.0, [1.0, 2.0, 3.0], 3)
    assert_allclose(out, [1.0, 2.0, 3.0])


def test_delay_ring_inside_a_larger_array_equals_delay_line():
    from campaign.model.blocks import delay_ring

    buf = np.zeros(6)
    arr = np.full(9, 7.0)
    arr[2:8] = 0.0
    w = 0
    for k in range(20):
        x = float(k * k)
        a = delay_line(buf, w, x, 2.5)
        b = delay_ring(arr, 2, 6, w, x, 2.5)
        assert a == b
        w = (w + 1) % 6
    assert arr[0] == arr[1] == arr[8] == 7.0  # outside the ring: untouched
