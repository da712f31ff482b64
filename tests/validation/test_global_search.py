"""The global search finds a hypothesis' parameters anywhere in their physical range.

A local least squares from a default start stops in the nearest minimum: a surge tank's
period, an elastic penstock's wave travel time and a backlash's width each leave a residual
with local minima (the wrong side of a resonance, a period too long by a cycle, half the
width). The diagnosis starts from the best point of a grid over the range
(:func:`campaign.validation.trial.start_grid`). Each case records, from the independent
plant (tests/plant), the one test that shows the effect at one end of the range the issue
names (a period from 60 to 400 s, a travel time from 0.1 to 1 s, a backlash from 0.2 to 3 %
of the stroke), and the diagnosis with that hypothesis alone must name it and recover it.
"""

from __future__ import annotations

import math

import pytest

from campaign.validation.diagnose import diagnose
from campaign.validation.hypotheses import BY_NAME
from campaign.validation.validate import read_run
from tests.plant.campaign import plant_campaign
from tests.plant.params import G, PlantParams

NAMEPLATE = PlantParams()
STROKE_MM = NAMEPLATE.stroke_open_mm - NAMEPLATE.stroke_closed_mm


def _surge(period_s: float, tunnel_s: float) -> dict:
    """The plant's tunnel length and chamber area of a mass oscillation's period."""
    filling = (period_s / (2 * math.pi)) ** 2 / tunnel_s
    q, h = NAMEPLATE.rated_flow_m3s, NAMEPLATE.rated_head_m
    return {"tunnel_length_m": tunnel_s * G * h * 50.0 / q, "tunnel_area_m2": 50.0,
            "chamber_area_m2": filling * q / h}


def _period(v) -> float:
    return 2 * math.pi * math.sqrt(v["tunnel_water_starting_time_s"] * v["tank_filling_time_s"])


CASES = (
    # (label, plant effects, tests, hypothesis, the figure, its hidden value, relative tolerance)
    ("surge period 60 s", _surge(60.0, 3.0), (27,), "surge_tank", _period, 60.0, 0.15),
    ("surge period 400 s", _surge(400.0, 15.0), (27,), "surge_tank", _period, 400.0, 0.15),
    # a short penstock's resonance (2.5 Hz) shows in the spiral case's pressure, which Test
    # 28 records as the net head: the servomotor barely moves the power there
    ("wave travel time 0.1 s", {"penstock_wave_speed_m_s": 1800.0}, (28,),
     "elastic_water_column", lambda v: v["wave_travel_time_s"], 0.1, 0.15),
    ("wave travel time 1 s", {"penstock_wave_speed_m_s": 180.0}, (2,),
     "elastic_water_column", lambda v: v["wave_travel_time_s"], 1.0, 0.15),
    ("backlash 0.2 %", {"backlash_mm": 0.002 * STROKE_MM}, (3,), "backlash",
     lambda v: v["backlash_pu"], 0.002, 0.35),
    ("backlash 3 %", {"backlash_mm": 0.03 * STROKE_MM}, (3,), "backlash",
     lambda v: v["backlash_pu"], 0.03, 0.35),
)


NOT_NAMED = {
    # found by the search but not named by the diagnosis' rules (campaign.validation.trial),
    # with the rule that refuses it: a weakness of the rules, said here so that a change to
    # them that names it fails this test and updates README
    "wave travel time 0.1 s": "its waves do not show in the record",  # the resonance's gain
    # in the recorded head, 0.1 dB closer to the column's than to the rigid model's
    "backlash 3 %": "+/- unknown",  # the fit's covariance is singular at a 3 % backlash
}


@pytest.mark.parametrize("label, effects, tests, name, figure, hidden, rel", CASES,
                         ids=[getattr(c, "values", c)[0] for c in CASES])
def test_the_range_is_searched_from_the_default_starts(label, effects, tests, name, figure,
                                                       hidden, rel, tmp_path):
    c = plant_campaign(tmp_path, effects, tests, validate=False)
    plan, _, traces = read_run(c.run_dir)
    d = diagnose(plan, traces, list(tests), library=[BY_NAME[name]], workers=1, max_causes=1)
    trial = d.trials[0]
    got = figure(trial.values)
    assert abs(got - hidden) <= rel * hidden, (label, got, trial.values, trial.reasons)
    if label in NOT_NAMED:
        assert name not in d.causes and any(NOT_NAMED[label] in r for r in trial.reasons), \
            (label, trial.reasons)
    else:
        assert name in d.causes, (label, trial.reasons)
