"""The verdicts of anticipated results: every metric has its real unit, a result that cannot
be judged says why, and a sweep's gain and phase are read at the frequency asked."""

from __future__ import annotations

import numpy as np
import pytest

from campaign.analysis.records import Figures, StepRecord, SweepRecord
from campaign.analysis.results import FREE_TEXT_REASON, METRICS, Measured, judge
from campaign.plan.schema import Expectation


def test_every_metric_has_a_real_unit():
    units = {unit for _, unit, _ in METRICS.values()}
    assert "signal unit" not in units and "1 = stable" not in units
    assert units <= {"pu", "s", "%", "pu/s", "Hz", "pu/pu", "deg", "yes/no"}


def _measured(**figures):
    return Measured(Figures(**figures), {"freq_dev": np.zeros(3)})


def test_free_text_is_not_judged_and_says_why():
    row = judge(Expectation(text="The gate follows closely."), _measured())
    assert row.verdict == "not judged" and row.reason == FREE_TEXT_REASON


def test_a_metric_not_computed_says_why():
    step = StepRecord(initial=0.8, final=0.9, change=0.1, dead_time_s=0.2, rise_time_s=100.0,
                      overshoot_pct=0.0, settling_time_s=None, peak=0.9, peak_time_s=280.0,
                      response="level", settled=False)
    dip = step.model_copy(update={"response": "excursion", "overshoot_pct": None,
                                  "peak_deviation": -0.02})
    m = _measured(step={"TU_pmec": step, "freq_dev": dip})
    row = judge(Expectation(metric="settling_time_s", signal="TU_pmec", max=30), m)
    assert row.verdict == "not computed" and "not settled within the record" in row.reason
    row = judge(Expectation(metric="overshoot_pct", signal="freq_dev", max=30), m)
    assert "excursion" in row.reason and "peak_deviation" in row.reason
    row = judge(Expectation(metric="peak_deviation", signal="freq_dev", max=-0.01), m)
    assert row.verdict == "pass" and row.unit == "pu" and row.actual == -0.02
    row = judge(Expectation(metric="steady_state_change", signal="gate", min=0), m)
    assert row.reason == "gate is not recorded in this test"


def test_a_sweep_is_read_at_the_frequency_asked():
    f = [0.01, 0.1, 1.0]
    sweep = SweepRecord(f_hz=f, gain=[2.0, 3.0, 4.0], phase_deg=[-10.0, -30.0, -190.0],
                        coherence=[1.0, 1.0, 1.0])
    m = _measured(sweep={"pid_out": sweep})

    def at(metric, hz):
        e = Expectation(metric=metric, signal="pid_out", frequency_hz=hz, min=-1e3)
        return judge(e, m)

    # log-frequency interpolation: 0.0316 Hz is halfway between 0.01 and 0.1 Hz
    assert at("sweep_gain", 10 ** -1.5).actual == pytest.approx(2.5)
    assert at("sweep_phase_deg", 10 ** -1.5).actual == pytest.approx(-20.0)
    assert at("sweep_phase_deg", 1.0).actual == pytest.approx(170.0)  # wrapped as the sinus'
    row = at("sweep_gain", 5.0)
    assert row.verdict == "not computed" and "outside the swept band" in row.reason


def test_a_sweep_metric_needs_its_frequency_and_no_other_does():
    with pytest.raises(ValueError, match=r"frequency_hz: missing; expected the frequency "
                                         r"sweep_gain is read at"):
        Expectation(metric="sweep_gain", signal="pid_out", min=0)
    with pytest.raises(ValueError, match=r"frequency_hz: sinus_gain is not read at a frequency"):
        Expectation(metric="sinus_gain", signal="pid_out", frequency_hz=0.05, min=0)


def test_a_tolerance_met_to_float_noise_is_met():
    e = Expectation(metric="steady_state_change", signal="gate", expected=0.1, tolerance=0.005)
    step = StepRecord(initial=0.7, final=0.795, change=0.1 - 0.005 - 1e-17, dead_time_s=0.1,
                      rise_time_s=1.0, overshoot_pct=0.0, settling_time_s=2.0, peak=0.8,
                      peak_time_s=3.0)
    assert judge(e, _measured(step={"gate": step})).verdict == "pass"
