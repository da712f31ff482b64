"""A hypothesis library of one's own: diagnose() and validate use the library they are given."""

from __future__ import annotations

import numpy as np
import pytest

from campaign.model.extensions import REGISTRY
from campaign.simulator import simulate
from campaign.validation.diagnose import diagnose
from campaign.validation.hypotheses import BY_NAME, LIBRARY, Hypothesis, Parameter
from campaign.validation.hypotheses.base import with_extension


def _start(plan):
    return 0.3


def _apply(plan, v):
    return with_extension(plan, "frequency_transducer_lag_s", v["lag_s"])


# not in the global library: a lag of the governor's frequency measurement
OWN = Hypothesis("governor_frequency_lag",
                 (Parameter("lag_s", 0.0, 2.0, _start, "lag of the frequency measurement"),),
                 _apply, "the PID output follows a frequency step late", "a frequency step")


def test_a_hypothesis_outside_the_global_library_is_fitted_and_named(example_plan):
    assert OWN.name not in BY_NAME
    test = example_plan.test(1)
    truth = with_extension(example_plan, "frequency_transducer_lag_s", 0.6)
    sim = simulate(truth, test, duration_s=40.0)
    rng = np.random.default_rng(3)
    noisy = {k: v + 2e-5 * rng.standard_normal(v.size) for k, v in sim.signals.items()}

    class Trace:
        time_s = sim.time_s
        signals = noisy

    d = diagnose(example_plan, {1: Trace}, [1], library=(OWN,), workers=1, max_causes=1)
    assert list(d.causes) == ["governor_frequency_lag"]
    assert d.causes["governor_frequency_lag"]["lag_s"] == pytest.approx(0.6, rel=0.05)


def test_every_hypothesis_applies_through_the_plans_validation(example_plan):
    # a value the plan's checks refuse is refused by apply too (no plan the loader would not load)
    with pytest.raises(ValueError, match="backlash_pu"):
        BY_NAME["backlash"].apply(example_plan, {"backlash_pu": 0.9})
    for h in LIBRARY:
        plan = h.apply(example_plan, h.start(example_plan))
        assert type(plan).model_validate(plan.model_dump()) == plan, h.name


def test_every_extension_key_is_a_plan_key(example_plan):
    assert [e.key for e in REGISTRY] == list(type(example_plan.extensions).model_fields)


def test_a_spawned_worker_gets_the_diagnosis_data_once_from_its_initializer():
    """Without fork (Windows), the jobs' shared dataset reaches each worker through the pool's
    initializer; with fork it is inherited and nothing is sent."""
    from threadpoolctl import threadpool_info, threadpool_limits

    from campaign.validation import diagnose as dg
    from campaign.validation.trial import SHARED

    before = {p["filepath"]: p["num_threads"] for p in threadpool_info()}
    try:
        dg._init_worker({"ds": "the dataset"})
        assert SHARED["ds"] == "the dataset"
        assert all(p["num_threads"] == 1 for p in threadpool_info() if p["user_api"] == "blas")
    finally:
        SHARED.clear()
        threadpool_limits(max(before.values(), default=1))  # as the session had them


def test_a_plan_value_marked_as_a_guess_is_calibrated(example_plan):
    from campaign.validation.hypotheses import CALIBRATED, calibrated

    assert calibrated(example_plan) == CALIBRATED  # no guess: the usual ones
    guessed = example_plan.model_copy(update={"guesses": [
        "governor.permanent_droop_pu", "governor.kp", "unit.inertia_constant_s",
        "unit.head_loss_at_rated_flow_m"]})
    got = calibrated(guessed)
    assert got[:len(CALIBRATED)] == CALIBRATED
    # kp is calibrated anyway; the inertia is no value the validation fits
    assert got[len(CALIBRATED):] == ("permanent_droop_pu", "head_loss_at_rated_flow_m")
