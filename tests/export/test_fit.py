"""The fit (:func:`campaign.export.fit.fit_standard`) on a known answer: a plan that is itself
an ideal HYGOV gives back its own HYGOV parameters within 1 % (R, r, Tr, Tw, At, qNL, and
the sum of the two lags Tf + Tg), from a start 15-40 % off."""

from __future__ import annotations

import numpy as np
import pytest

from campaign.export.fit import fit_standard, validated_plan
from campaign.export.mapping import start_values
from campaign.export.models import HYGOV
from campaign.simulator import simulate
from export.cases import ideal_hygov, plan_from

# the ideal HYGOV the plan of cases.ideal_hygov is
TRUE = {"R": 0.05, "r": 0.4, "Tr": 5.0, "Tg": 0.2}  # and TW = Tw by Equation 1 (1.495 s)


@pytest.fixture(scope="module")
def plan():
    return plan_from(ideal_hygov, numbers=(1, 4), duration_s=60.0)


def test_the_one_to_one_values_are_the_plans(plan):
    v = start_values(HYGOV, plan, [1, 4])
    for name, value in TRUE.items():
        assert v[HYGOV.index(name)] == pytest.approx(value, rel=2e-3), name
    assert v[HYGOV.index("TW")] == pytest.approx(plan.unit.tw_s)


def test_an_ideal_hygov_plan_fits_its_own_hygov(plan):
    traces = {n: simulate(plan, plan.test(n)) for n in (1, 4)}
    truth = start_values(HYGOV, plan, [1, 4])
    start = truth.copy()
    for name, factor in (("R", 1.3), ("r", 0.7), ("Tr", 1.4), ("Tf", 3.0), ("Tg", 0.75),
                         ("TW", 1.25), ("At", 0.85), ("qNL", 1.3)):
        start[HYGOV.index(name)] *= factor
    fit = fit_standard(HYGOV, plan, validated_plan(plan, {}), traces, [1, 4], start=start,
                       step_s=0.001)
    assert fit.cost < 1e-3 * fit.cost_start
    for name in ("R", "r", "Tr", "TW", "At", "qNL"):
        i = HYGOV.index(name)
        assert fit.values[i] == pytest.approx(truth[i], rel=0.01), name
    # the plan has no frequency filter, HYGOV's shortest is 5 ms: the two lags in series
    # (told apart only by the first tenth of a second after the step) sum to the servo's
    f, g = HYGOV.index("Tf"), HYGOV.index("Tg")
    assert fit.values[f] + fit.values[g] == pytest.approx(0.2, rel=0.01)
    assert fit.values[f] < 0.02
    assert np.all(fit.values == np.clip(fit.values, [p.lower for p in HYGOV.params],
                                        [p.upper for p in HYGOV.params]))
