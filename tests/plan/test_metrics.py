"""The plan accepts an anticipated result exactly where the analysis can compute it.

The plan checks each anticipated result against :data:`campaign.analysis.scope.METRIC_SCOPE`
when it loads; here the analysis itself runs on simulated tests of every family, and every
(metric, signal) the plan refuses for a test must be one the analysis never computes on it.
"""

from __future__ import annotations

import pytest

from campaign.analysis.results import METRICS, analyse_test
from campaign.analysis.scope import AT_FREQUENCY, METRIC_SCOPE, families
from campaign.plan import SIGNALS, load_plan, schema
from campaign.plan.schema import LoadStep
from campaign.simulator import simulate

from .cases import EXAMPLE

NUMBERS = (1, 2, 3, 4, 12)
"""A frequency step, the sweep, the sinus, a closed-loop load step and a gate ramp."""


@pytest.fixture(scope="module")
def analyses():
    plan = load_plan(EXAMPLE)
    out = []
    for number in NUMBERS:
        test = plan.test(number)
        if number == 2:  # a shorter sweep, to the same 5 Hz
            test = test.model_copy(update={"duration_s": 130.0, "disturbance": test.disturbance
                                           .model_copy(update={"sweep_duration_s": 110.0})})
        out.append(test)
    # a load step stopped at the frequency limit: stop_time_s is computed
    out.append(plan.test(4).model_copy(update={
        "disturbance": LoadStep(kind="load_step", amplitude_pu=0.5), "duration_s": 30.0}))
    every = [schema.Expectation.model_construct(  # each (metric, signal), unchecked
        metric=m, signal=sig, expected=None, tolerance=None, min=-1e9, max=None, text=None,
        frequency_hz=0.05 if m in AT_FREQUENCY else None)
        for m in METRICS for sig in (None, *SIGNALS)]
    results = []
    for test in out:
        r = simulate(plan, test)
        judged = test.model_copy(update={"anticipated": every})
        rows = analyse_test(plan, judged, r.time_s, r.signals, r.stop_time_s).expectations
        results.append((test, rows))
    return results


IGNORE_THE_SIGNAL = {"resonance_hz", "stable", "droop_pu", "stop_time_s"}
"""Figures of one signal whatever an expectation names (TU_pelec's resonance, the island
frequency's stability): the plan refuses another signal's name on purpose, since the value
would not be that signal's."""


def _accepted(metric, signal, test) -> bool:
    """Whether the plan's models accept the anticipated result on this test."""
    family, signals, needs = METRIC_SCOPE[metric]
    wrong_signal = signal is not None and signals is not None and signal not in signals
    if wrong_signal and metric not in IGNORE_THE_SIGNAL:
        return False
    if needs and signal is None:
        return False
    return family in families(test.disturbance.kind, test.mode)


def test_every_metric_of_the_analysis_is_declared():
    assert list(METRIC_SCOPE) == list(METRICS)
    assert schema.METRICS == tuple(METRICS)


def test_what_the_plan_refuses_the_analysis_never_computes(analyses):
    computed = set()
    for test, rows in analyses:
        for row in rows:
            if row["verdict"] != "not computed":
                computed.add(row["metric"])
                assert _accepted(row["metric"], row["signal"], test), (test.number, row)
    # and each metric the plan accepts is computed somewhere
    assert computed == set(METRICS)


def test_the_plan_refuses_exactly_the_others():
    plan = load_plan(EXAMPLE)
    sinus, step = plan.test(3), plan.test(1)
    ok = schema.Expectation(metric="sinus_gain", signal="gate", min=0)
    schema.Test.model_validate(sinus.model_dump() | {"anticipated": [ok.model_dump()]})
    with pytest.raises(ValueError, match=r"anticipated\[0\]\.metric: sinus_gain is computed on "
                       r"sinus tests only, and test #1 is a open_loop frequency_step test"):
        schema.Test.model_validate(step.model_dump() | {"anticipated": [ok.model_dump()]})
