"""The one formatter of the reports and the terminal: sensible significant figures relative to
the quantity's scale, no float noise, no signed zero."""

from __future__ import annotations

import re

import pytest

from campaign.analysis.records import StepRecord
from campaign.plan.schema import Expectation
from campaign.report.chapters.tests import step_cells
from campaign.report.formatting import (
    DASH,
    fmt_actual,
    fmt_expected,
    fmt_fixed,
    fmt_value,
    row_scale,
)

NOISE = re.compile(r"e-1[0-9]|-0\.0+\b|^-0$")
"""What float noise looks like once printed (the issue's ``-4.311e-16``, ``-0.0000``)."""


@pytest.mark.parametrize("x, scale, want", [
    (1e-16, 0.05, "0"),                # float noise beside a 0.05 pu change
    (-4.311366e-16, 0.0206, "0"),      # the bench's 'initial' frequency deviation
    (-0.0029912977936, 0.0206, "-0.00299"),
    (0.8526315789, 0.9, "0.8526"),
    (-0.00001, 0.9, "0"),              # rounds to zero at this scale: no '-0.0000'
    (2.22e-13, None, "0"),             # the '2.22e-13 %' overshoot
    (74.99999999999994, None, "75"),
    (-0.02892312260434493, None, "-0.02892"),
    (0.0, None, "0"),
    (None, None, DASH),
    (float("nan"), 0.05, DASH),
    (True, None, "yes"),
])
def test_fmt_value(x, scale, want):
    got = fmt_value(x, scale=scale)
    assert got == want
    assert not NOISE.search(got)


def test_fmt_fixed_has_no_signed_zero():
    assert fmt_fixed(-0.00001, 4) == "0.0000"
    assert fmt_fixed(-1.2e-3, 2) == "0.00"
    assert fmt_fixed(-15.2, 1) == "-15.2"


def test_row_scale():
    assert row_scale(-4.3e-16, -0.00299, None, -0.0206) == pytest.approx(0.0206)
    assert row_scale(None, float("nan")) is None


def test_a_step_row_of_the_bench_frequency_reads_without_noise():
    # the bench's Test #4 frequency deviation: its initial level is -4.311e-16 pu; a dip to
    # -0.0206 pu that recovers to -0.003 pu: an excursion, no 587 % overshoot
    record = StepRecord(initial=-4.311366e-16, final=-0.00299, change=-0.00299,
                        dead_time_s=0.01, rise_time_s=None, overshoot_pct=None,
                        settling_time_s=16.41, peak=None, peak_time_s=None,
                        response="excursion", peak_deviation=-0.020559,
                        peak_deviation_time_s=4.18, settled=True)
    cells = step_cells(record)
    assert cells == ["0", "-0.00299", "-0.00299", "0.01", DASH, DASH, "-0.02056", "4.18", "16.4"]
    level = record.model_copy(update={"response": "level", "overshoot_pct": 8.71,
                                      "settling_time_s": None, "settled": False})
    cells = step_cells(level)
    assert cells[5] == "8.71" and cells[6] == DASH and cells[-1] == "not settled"


def test_a_yes_or_no_metric_reads_yes_or_no():
    e = Expectation(metric="stable", signal="freq_dev", min=1)
    assert fmt_expected(e) == "yes"  # not "≥ 1"
    assert fmt_actual("stable", 1.0) == "yes" and fmt_actual("stable", 0.0) == "no"
    assert fmt_actual("droop_pu", 0.04999999999940897) == "0.05"
