"""The validation chapter's figures: the sweep as a Bode overlay of the test and its models,
the time overlays filtered with their residuals."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from scipy import signal

from campaign.plan import load_plan
from campaign.report.chapters.figure_list import FigureList
from campaign.report.chapters.model_curves import ModelCurves
from campaign.report.chapters.validation_figures import validation_figures
from campaign.report.style import MODEL_COLORS, SIGNAL_COLORS
from campaign.run_folder import write_columns_csv

from .conftest import EXAMPLE


@pytest.fixture(scope="module")
def plan():
    return load_plan(EXAMPLE)


def test_the_sweep_is_compared_as_gain_and_phase_of_the_test_and_each_model(plan, tmp_path):
    test = plan.test(2)
    d = test.disturbance
    assert d.kind == "frequency_sweep"
    fs = 20.0
    t = np.arange(0.0, test.start_s + d.sweep_duration_s + 20.0, 1 / fs)
    on = t >= test.start_s
    freq = np.where(on, 0.001 * signal.chirp(t - test.start_s, d.start_hz, d.sweep_duration_s,
                                             d.end_hz, method="logarithmic"), 0.0)
    freq[t > test.start_s + d.sweep_duration_s] = 0.0
    # the gate: 2 pu/pu through a 0.5 s lag of the frequency error; the classical model half
    b, a = signal.bilinear([2.0], [0.5, 1.0], fs)
    gate = 0.78 + signal.lfilter(b, a, -freq)
    columns = {"time_s": t, "freq_dev_measured_pu": freq, "gate_measured_pu": gate,
               "gate_plan_pu": gate, "gate_classical_pu": 0.78 + 0.5 * (gate - 0.78)}
    (tmp_path / "validation").mkdir()
    write_columns_csv(tmp_path / "validation" / "2.csv", columns)
    run = SimpleNamespace(plan=plan, source="bench", validation={"tests": [2]},
                          path=lambda name, what: tmp_path / name)
    figures = FigureList()
    (job,) = validation_figures(run, figures, ModelCurves(run))
    assert job.id == "fig-val-t2-bode-gate" and "gain and phase" in job.caption
    curves = {c.label: c for c in job.make.args[0]}
    assert list(curves) == ["Test", "Plan's model", "Classical model"]
    assert curves["Test"].color == SIGNAL_COLORS["gate"]
    assert curves["Classical model"].color == MODEL_COLORS["classical"]
    test_c, classical = curves["Test"], curves["Classical model"]
    f = test_c.f_hz
    band = (f > 0.02) & (f < 1.0)
    expected = 2.0 / np.sqrt(1 + (2 * np.pi * f[band] * 0.5) ** 2)
    np.testing.assert_allclose(test_c.gain[band], expected, rtol=0.05)
    np.testing.assert_allclose(classical.gain[band], 0.5 * test_c.gain[band], rtol=1e-3)
    np.testing.assert_allclose(test_c.phase_deg[band],
                               -np.degrees(np.arctan(2 * np.pi * f[band] * 0.5)), atol=3.0)
    fig = job.make()
    gain_ax, phase_ax = fig.axes[:2]
    assert gain_ax.get_xscale() == "log" and phase_ax.get_xlabel() == "Frequency [Hz]"
