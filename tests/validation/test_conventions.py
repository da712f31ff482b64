"""Known answers of the diagnosis' statistics: the sandwich covariance of structured
residuals, the conventions as nuisance parameters, the recorder's lag, the injected signal's
alignment, the lag between a record and a model, and the engineering scale of a cause."""

from __future__ import annotations

import numpy as np
import pytest

from campaign.trace import Trace
from campaign.validation.compare import lag_s
from campaign.validation.conventions import (
    CONVENTIONS,
    input_late,
    marginal,
    recorder_lag,
    refitted,
    variant,
)
from campaign.validation.fit import Dataset, hac_covariance, residuals, stack


def _ar1(rng, n, a):
    e = np.zeros(n)
    w = rng.normal(0.0, 1.0, n)
    for i in range(1, n):
        e[i] = a * e[i - 1] + w[i]
    return e


@pytest.mark.parametrize("a", [0.0, 0.5, 0.9])
def test_the_sandwich_counts_correlated_residuals_as_fewer_samples(a):
    """The mean of AR(1) noise: its variance is (1 + a) / (1 - a) times the white one's (the
    long-run variance), within the Bartlett window's bias (about 20 % at a = 0.9)."""
    rng = np.random.default_rng(3)
    n = 20_000
    jac = np.ones((n, 1))
    ratios = []
    for _ in range(4):
        e = _ar1(rng, n, a)
        ratios.append(hac_covariance(jac, e, [n])[0, 0] / (e.var() / n))
    expected = (1 + a) / (1 - a)
    assert np.mean(ratios) == pytest.approx(expected, rel=0.25)


def test_the_sandwich_blocks_are_independent():
    """Two blocks of white noise: the same covariance as one block of both."""
    rng = np.random.default_rng(4)
    e = rng.normal(size=4000)
    jac = np.column_stack([np.ones(4000), np.linspace(0, 1, 4000)])
    one = hac_covariance(jac, e, [4000])
    two = hac_covariance(jac, e, [2000, 2000])
    assert two == pytest.approx(one, rel=0.15)


def test_a_collinear_convention_costs_its_prior_spread_and_an_orthogonal_one_nothing():
    """A linear model y = theta x with a nuisance column u c: where c is x itself, the data
    cannot tell theta from u, and the marginal variance is the fit's plus the prior's (one
    standard deviation of u moves theta by one); where c is orthogonal to x, nothing."""
    n = 200
    x = np.linspace(-1.0, 1.0, n)
    jac = x[:, None]
    r = np.zeros(n)  # at the fit
    scale = 0.01  # the residual's variance per unit of J^T J
    fit_var = scale / (x @ x)
    _, cov, _ = marginal(jac, r, x[:, None], scale)
    assert cov[0, 0] == pytest.approx(fit_var + 1.0, rel=1e-9)
    orthogonal = np.sign(np.sin(8 * np.pi * x)) * (np.abs(x) < 2)
    orthogonal -= (orthogonal @ x) / (x @ x) * x
    _, cov, _ = marginal(jac, r, orthogonal[:, None], scale)
    assert cov[0, 0] == pytest.approx(fit_var, rel=1e-6)


def test_the_data_correct_a_parameter_for_the_convention_they_show():
    """Residuals that are exactly a convention's column: the nuisance takes them, at its
    prior's pull toward zero, and the parameter moves as much as it had absorbed."""
    n = 400
    t = np.linspace(0.0, 1.0, n)
    x = t.copy()
    c = t ** 2  # the convention's column (one standard deviation of it)
    # a fit of theta alone to data c: theta absorbs the projection of c on x
    theta = (c @ x) / (x @ x)
    r = theta * x - c
    step, cov, amounts = marginal(x[:, None], r, c[:, None], scale=1e-6)
    assert amounts[0] == pytest.approx(1.0, rel=1e-3)  # the data show one std of it
    assert step[0] == pytest.approx(-theta, rel=1e-3)  # theta goes back to zero
    # and one Gauss-Newton step of a convention alone moves theta by its projection
    assert refitted(x[:, None], np.zeros(n), -c)[0] == pytest.approx(theta, rel=1e-9)


def test_the_recorder_lag_is_exact_for_a_ramp():
    dt = 0.01
    t = np.arange(0.0, 2.0, dt)
    u = np.where(t > 0.5, t - 0.5, 0.0)
    tau = 0.05
    exact = np.where(t > 0.5, (t - 0.5) - tau * (1 - np.exp(-(t - 0.5) / tau)), 0.0)
    assert np.max(np.abs(recorder_lag(u, tau, dt) - exact)) < 1e-12
    assert recorder_lag(u, 0.0, dt) is u


def test_the_lag_of_a_record_behind_a_model_has_its_sign(example_plan):
    t = np.arange(0.0, 40.0, 0.01)
    model = np.where(t > 10, 1 - np.exp(-(t - 10) / 2.0), 0.0)
    late = np.where(t > 10.25, 1 - np.exp(-(t - 10.25) / 2.0), 0.0)
    noisy = late + np.random.default_rng(0).normal(0.0, 0.01, t.size)
    assert lag_s(t, late, model, 10.0) == pytest.approx(0.25, abs=1e-6)
    assert lag_s(t, model, late, 10.0) == pytest.approx(-0.25, abs=1e-6)
    assert lag_s(t, noisy, model, 10.0, window_s=10.0) == pytest.approx(0.25, abs=0.01)
    assert np.isnan(lag_s(t, np.zeros_like(t), model, 10.0))


def test_a_late_injection_moves_only_the_replayed_signal(example_plan):
    n = 500
    t = np.arange(n) * 0.01
    f = np.where(t > 1.0, -0.005, 0.0)
    tr = Trace(t, {"freq_dev": f, "gate": np.linspace(0.5, 0.6, n)})
    out = input_late(example_plan, {1: tr}, 2)[1]
    assert np.array_equal(out.signals["freq_dev"][2:], f[:-2])
    assert out.signals["freq_dev"][0] == f[0]
    assert np.array_equal(out.signals["gate"], tr.signals["gate"])


def test_every_convention_applies_at_its_amounts(example_plan):
    """Each convention gives a plan the schema accepts (or a dataset variant) at its
    standard deviation and at every amount it is searched over, and changes the residual."""
    from campaign.validation.replay import replay

    test = example_plan.test(1).model_copy(update={"duration_s": 30.0})
    plan = example_plan.model_copy(update={"tests": [test]})
    sim = replay(plan, test, Trace(np.arange(0, 30.0001, 0.01), {}))
    rng = np.random.default_rng(1)
    trace = Trace(sim.time_s, {k: sim.signals[k] + rng.normal(0, 1e-4, sim.time_s.size)
                               for k in ("freq_dev", "pid_out", "gate", "TU_pelec")})
    ds = Dataset.build(plan, {1: trace})
    base = stack(residuals(ds, plan))
    for conv in CONVENTIONS:
        for amount in (conv.std, *conv.amounts):
            ds_k, plan_k = variant(ds, plan, conv, amount)
            r = stack(residuals(ds_k, plan_k))
            assert r.shape == base.shape
            if conv.name not in ("head_filter",):  # Test #1 records no head
                assert np.max(np.abs(r - base)) > 0, (conv.name, amount)
