"""The Trollheim hour (``../shared/real-plant/trollheim/``): the published model against a
real unit's operating records, end to end from the plan in ``plans/trollheim/``.

What the data show is computed here independently, from the CSV itself: the net head's
steady fall with the flow (the head loss) and the free oscillation of the net head after the
stop (the surge tank's mass oscillation). The validation must name the head loss at the value
the steady points give, and its fitted surge tank, even where it does not name it, must
oscillate at the measured period rather than the published model's.

Skipped, saying why, where ``../shared`` is absent (a user's fresh clone).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from campaign.analysis.operating import (
    free_oscillation,
    head_loss_coefficient,
    steady_windows,
    window_mask,
)
from campaign.runner import run_plan
from campaign.validation.records import Validation
from campaign.validation.validate import validate_run

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "real-plant" / "trollheim" / "trollheim_1h.csv"
PLAN = ROOT / "plans" / "trollheim" / "trollheim.yaml"
PUBLISHED_PERIOD_S = 2 * math.pi * math.sqrt(4496.5 * 9.079 / (9.81 * 31.17))  # 72.6 s

pytestmark = pytest.mark.skipif(
    not DATA.is_file(), reason=f"the Trollheim records are not on this machine ({DATA} is "
    "absent: they live in ../shared, never in this repository)")


@pytest.fixture(scope="module")
def hour():
    return pd.read_csv(DATA)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("trollheim") / "run"
    return run_plan(PLAN, out=out, source="bench")


@pytest.fixture(scope="module")
def validated(run):
    out = run.folder
    # the governor's test (#2) is left out: its misfit is the unknown governor's, and the
    # hydraulics are told on the ramps and the stop
    return Validation.model_validate(validate_run(out, tests=[1, 3]))


def test_the_data_show_a_head_loss_of_8_m_and_an_89_s_oscillation(hour):
    t = hour.time_s.to_numpy(dtype=float)
    q, h = hour.flow_m3s.to_numpy(), hour.net_head_m.to_numpy()
    windows = steady_windows(t, q, h, tolerance=(0.5, 1.0), window_s=120.0)
    m = window_mask(t, windows)
    loss = head_loss_coefficient(q[m], h[m])
    assert 7.5 < loss.loss_at(37.0) < 9.0
    after = t >= 2700.0
    osc = free_oscillation(t[after], h[after], n_modes=3)
    assert 85.0 < osc.modes[0].period_s < 93.0
    assert osc.modes[0].period_s > 1.15 * PUBLISHED_PERIOD_S  # a fifth longer


def test_every_anticipated_result_of_the_hour_is_judged_and_holds(run, hour):
    verdicts = {(n, e.metric, e.signal): (e.verdict, e.actual)
                for n, r in run.analyses.items() for e in r.expectations}
    assert set(verdicts) == {(1, "max_value", "TU_pelec"), (1, "min_value", "head"),
                             (2, "min_value", "TU_pelec")}
    assert all(v == "pass" for v, _ in verdicts.values()), verdicts
    # against the CSV itself: the hour's largest power in Test #1's window (860-1160 s)
    t = hour.time_s.to_numpy(dtype=float)
    window = (t >= 870) & (t <= 1160)
    largest_mw = float(hour.power_mw.to_numpy()[window].max())
    assert verdicts[(1, "max_value", "TU_pelec")][1] * 130.0 == pytest.approx(largest_mw, abs=0.5)


def test_the_head_loss_is_named_at_the_steady_points_value(validated, hour):
    t = hour.time_s.to_numpy(dtype=float)
    q, h = hour.flow_m3s.to_numpy(), hour.net_head_m.to_numpy()
    m = window_mask(t, steady_windows(t, q, h, tolerance=(0.5, 1.0), window_s=120.0))
    steady_loss_m = head_loss_coefficient(q[m], h[m]).loss_at(37.0)
    assert validated.verdict == "extended"
    names = [c.name for c in validated.causes]
    assert names[0] == "head_loss", names
    cause = validated.causes[0]
    got, sigma = cause.parameters["head_loss_at_rated_flow_m"], \
        cause.uncertainty["head_loss_at_rated_flow_m"]
    # the published 22.6 m is far outside; the steady points' value within two sigmas
    assert abs(got - 22.6) > 5 * sigma
    assert abs(got - steady_loss_m) < 2 * sigma + 0.5, (got, sigma, steady_loss_m)
    # the gain on the head, in engineering units: the NRMSE of its changes falls by 3/4
    for n in (1, 3):
        e = validated.change_nrmse[n]["head"]
        assert e.extended < 0.35 * e.baseline, (n, e)


def test_the_fitted_surge_tank_oscillates_at_the_measured_period(validated, hour):
    trials = [r for r in validated.ranking if r.name == "surge_tank" and r.delta_bic is not None]
    assert trials, "the surge tank was never fitted beside the head loss"
    v = trials[-1].parameters
    period = 2 * math.pi * math.sqrt(v["tunnel_water_starting_time_s"] * v["tank_filling_time_s"])
    t = hour.time_s.to_numpy(dtype=float)
    after = t >= 2700.0
    measured = free_oscillation(t[after], hour.net_head_m.to_numpy()[after], n_modes=3)
    assert abs(period - measured.modes[0].period_s) < 0.05 * measured.modes[0].period_s
    # a wrong cause is worse than unexplained: named only if its criterion holds
    named = "surge_tank" in [c.name for c in validated.causes]
    assert named == (trials[-1].kept is True)


def test_the_clipped_speed_and_the_records_rate_are_said():
    from campaign.bench import load_bench_test
    from campaign.errors import RecordingError
    from campaign.plan import load_plan

    plan = load_plan(PLAN)
    tr = load_bench_test(plan, plan.test(1), PLAN.parent)
    assert tr.recorded_rate_hz == pytest.approx(1.0)
    fast = plan.test(1).model_copy(update={"filter_cutoff_hz": 0.6})
    with pytest.raises(RecordingError, match="Nyquist"):
        load_bench_test(plan, fast, PLAN.parent)
    assert np.isfinite(tr.signals["head"]).all()
    # the speed sensor reads 370 rpm from the stop on (Test #3's window: 2400-3600 s)
    stop = load_bench_test(plan, plan.test(3), PLAN.parent)
    clipped = [note for note in stop.notes if "clipped" in note]
    assert len(clipped) == 1 and "freq_dev" in clipped[0], stop.notes
    assert not [note for note in tr.notes if "clipped" in note]


def test_the_records_identify_the_period_the_published_model_misses(validated, hour):
    by_name = {x.name: x for x in validated.identified}
    period = by_name["free_oscillation_period_s"]
    t = hour.time_s.to_numpy(dtype=float)
    after = t >= 2700.0
    measured = free_oscillation(t[after], hour.net_head_m.to_numpy()[after], n_modes=3)
    assert period.value == pytest.approx(measured.modes[0].period_s, abs=1.0)
    assert period.std < 1.0
    # the same function on the plan's replay gives the published tank's own period
    assert period.plan == pytest.approx(PUBLISHED_PERIOD_S, rel=0.01)
    # the ramp's flow: the record's full-gate flow is above the guessed characteristic's
    flows = [x for x in validated.identified if x.name == "ramp_flow_at_largest_stroke_m3s"]
    assert flows and all(x.value > x.plan for x in flows)
