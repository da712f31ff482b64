"""The diagnosis as a statistical test, on a seeded fleet of independent plants with random
conventions (:mod:`tests.plant.fleet`): 10 control plants and 10 effect plants, the CI
version of ``benchmarks/diagnosis_power.py`` with the same rules and the same thresholds.

With 10 plants a family, the thresholds read: no cause named on a control plant (a
false-discovery rate of at most 2 %), the hidden cause alone named on at least 9 of the
effect plants (power of 85 %), no wrong cause named (at most 2 %), the named parameter within
its tolerance and the reported 95 % interval holding the hidden value on at least 90 % of
those named. Each plant is drawn, recorded, run and validated through files, two at a time.
"""

from __future__ import annotations

import math

import pytest

from campaign.validation.fleet import map_jobs
from tests.plant.fleet import fleet_job, score

SEED = 1
PLANTS = 10
THRESHOLDS = {"false_discovery_rate": 0.02, "power": 0.85, "wrong_rate": 0.02,
              "coverage": 0.90, "accuracy": 0.90}


@pytest.fixture(scope="module")
def fleet(tmp_path_factory):
    root = tmp_path_factory.mktemp("fleet")
    specs = [(SEED, family, i, str(root / f"{family}-{i:03d}"), False)
             for family in ("control", "effect") for i in range(PLANTS)]
    outcomes = [o for _, o in map_jobs(fleet_job, specs, workers=2)]
    return outcomes, score([o for o in outcomes if not o.get("error")])


def _table(outcomes) -> str:
    rows = []
    for o in sorted(outcomes, key=lambda o: o["label"]):
        checked = "; ".join(f"{c['parameter']} {c['fitted']:.4g} (hidden {c['hidden']:.4g} "
                            f"+/- {c['uncertainty']:.2g})" for c in o.get("checked", {}).values())
        rows.append(f"{o['label']:44s} {o.get('verdict', 'error'):11s} "
                    f"{', '.join(o.get('named', [])) or '-':40s} {checked}"
                    + (f" ERROR {o['error'][-300:]}" if o.get("error") else ""))
    return "\n".join(rows)


def test_no_plant_fails(fleet):
    outcomes, _ = fleet
    assert not [o for o in outcomes if o.get("error")], _table(outcomes)


def test_no_cause_is_named_on_a_control_plant(fleet):
    outcomes, s = fleet
    assert s["control"] == PLANTS
    assert s["false_discoveries"] / s["control"] <= THRESHOLDS["false_discovery_rate"], \
        _table(outcomes)
    # and the verdict says what the plan's model is: adequate within its tolerance
    assert s["verdict_right"] == s["control"], _table(outcomes)


def test_the_hidden_cause_alone_is_named_on_the_effect_plants(fleet):
    outcomes, s = fleet
    assert s["effect"] == PLANTS
    assert s["alone"] >= math.ceil(THRESHOLDS["power"] * s["effect"]), _table(outcomes)
    assert s["wrong"] / s["effect"] <= THRESHOLDS["wrong_rate"], _table(outcomes)


def test_the_named_parameters_are_accurate_and_their_intervals_honest(fleet):
    outcomes, s = fleet
    assert s["checked"] >= math.ceil(THRESHOLDS["power"] * PLANTS)
    assert s["within"] >= math.ceil(THRESHOLDS["accuracy"] * s["checked"]), _table(outcomes)
    assert s["covered"] >= math.ceil(THRESHOLDS["coverage"] * s["checked"]), _table(outcomes)
