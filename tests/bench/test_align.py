"""Finding a disturbance's instant; the plan's grid."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from campaign.bench.align import find_departure, plan_grid, resample


def test_departure_of_a_small_noisy_step():
    rng = np.random.default_rng(7)
    t = np.arange(0, 30, 0.01)
    for t_step in (4.0, 11.11, 23.5):
        x = 0.5 + 1e-3 * (t >= t_step) + 1e-4 * rng.standard_normal(t.size)  # 10 sigma
        dep = find_departure(t, x, baseline_s=3.0)
        assert abs(dep.time_s - t_step) <= 0.02 + 1e-9
        assert dep.level == pytest.approx(0.5, abs=5e-5)
        assert dep.noise == pytest.approx(1e-4, rel=0.2)
    assert find_departure(t, np.ones_like(t), baseline_s=3.0) is None


@pytest.mark.parametrize("t0", [11.0, 11.003, 11.0099])
def test_clean_ramp_and_sinus_found_at_their_start(t0):
    t = np.arange(0, 30, 0.01)
    tau = np.clip(t - t0, 0, None)
    ramp = 0.7 + 0.01 * tau
    sinus = 0.005 * np.sin(2 * np.pi * 0.05 * tau)
    for x in (ramp, sinus):
        assert find_departure(t, x, baseline_s=5.0).time_s == pytest.approx(t0, abs=2e-4)


def test_clean_step_found_at_its_first_sample():
    t = np.arange(0, 30, 0.01)
    x = -0.005 * (t >= 12.345) + 0.001 * (t >= 12.345) * (t - 12.345)
    assert find_departure(t, x, baseline_s=5.0).time_s == pytest.approx(12.35)


def test_plan_grid_and_resample():
    assert_allclose(plan_grid(1.0, 100.0), np.arange(101) / 100.0)
    assert plan_grid(0.999, 100.0).size == 100
    assert plan_grid(2.0 + 1e-12, 4.0).size == 9
    assert_allclose(resample(np.r_[0.0, 1.0], np.r_[0.0, 2.0], np.r_[-1, 0.25, 3]), [0, 0.5, 2])
