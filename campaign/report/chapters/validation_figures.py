"""The validation chapter's figures: each validated test against its replays on the plan's
model, the extended model and the classical model (like Figures 18-20), and the sweep as a
Bode overlay.

A time overlay shows the record filtered as the methodology filters it (the test's
Butterworth filter), the raw record light behind, the models, and the residuals (the
filtered record less each model) beneath; the gate as its change from the initial stroke,
so that an initial-stroke offset of a model hides no dynamics; a zoom panel where the test's
verdicts are made (:func:`~.test_figures.zoom_of`). The frequency sweep is compared as gain
and phase against frequency (test, plan's model, extended model, classical model), each
computed from the replays as the analysis computes the test's
(:func:`campaign.analysis.frequency.sweep_response`).
"""

from __future__ import annotations

import numpy as np

from ...analysis.frequency import sweep_response
from ..style import MODEL_COLORS, MODEL_DASHES, signal_color
from .figure_list import BodeCurve, FigureList, axis_of
from .test_figures import (
    figure_window,
    filter_words,
    model_series,
    record_overlay,
    test_filter,
    zoom_of,
)

VALIDATION_SIGNALS = (("freq_dev", "frequency deviation"),
                      ("gate", "gate servomotor stroke"),
                      ("TU_pelec", "electric power TU_pelec"),
                      ("head", "net head"),
                      ("flow", "turbine flow"))
"""The signals of a validated test's overlays, where recorded: (bench name, words)."""
MODELS = (("plan", "Plan's model"), ("extended", "Extended model"),
          ("classical", "Classical model"))
"""The models of an overlay: (the overlay's column key, label)."""
BODE_SIGNALS = (("gate", "gate servomotor stroke"), ("TU_pelec", "electric power TU_pelec"))
"""The sweep's responses compared as Bode overlays."""


def validation_figures(run, figures: FigureList, curves) -> list:
    """Add each validated test's figures to ``figures``: the frequency deviation (closed
    loop tests), the gate and the electric power, measured and simulated, or a sweep's
    Bode overlays."""
    v = curves.validation
    out = []
    for n in v.tests:
        overlay = curves.overlay(n)
        if overlay is None:
            continue
        test = run.plan.test(n)
        if test.disturbance.kind == "frequency_sweep":
            out.extend(_bode_overlays(figures, test, overlay, bool(v.causes)))
            continue
        out.extend(_time_overlays(figures, run, test, overlay, bool(v.causes)))
    return out


def _models(overlay, sig, with_extended):
    return [(key, label) for key, label in MODELS
            if (sig, key) in overlay.columns and not (key == "extended" and not with_extended)]


def _time_overlays(figures, run, test, overlay, with_extended) -> list:
    n = test.number
    t = overlay.time_s
    fs_hz = 1.0 / float(np.median(np.diff(t)))
    filt = test_filter(test, fs_hz)
    win = figure_window(test, run.analysis(n), float(t[-1]))
    out = []
    for sig, what in VALIDATION_SIGNALS:
        if (sig, "measured") not in overlay.columns or (
                sig == "freq_dev" and test.mode != "closed_loop"):
            continue
        models = [model_series(key, label, t, overlay.columns[sig, key])
                  for key, label in _models(overlay, sig, with_extended)]
        measured = overlay.columns[sig, "measured"]
        o = record_overlay(sig, "Test", t, measured, models, filt)
        if sig == "gate":
            axis = axis_of("gate", run.plan.unit, change=True, quantity="Gate stroke")
        else:
            axis = axis_of(sig, run.plan.unit, measured)
        zoom = _zoom(test, sig, float(t[-1]))
        change = " (change from the initial stroke)" if sig == "gate" else ""
        out.append(figures.overlay_plot(
            f"fig-val-t{n}-{sig.lower()}",
            f"Test #{n}. Test and simulations: {what}{change}"
            f"{filter_words(test, filt, zoom)}; the residuals (test − model) beneath",
            [o], axis, start_s=test.start_s, window=win, zoom=zoom, deviation=sig == "gate"))
    return out


def _zoom(test, sig: str, t_end: float):
    """The zoom where a test's verdicts are made: the gate's fast opening after a frequency
    step, the water hammer in the power (a frequency step's, a load step's)."""
    if sig == "TU_pelec":
        return zoom_of(test, t_end, "water hammer")
    if sig == "gate" and test.disturbance.kind == "frequency_step":
        return zoom_of(test, t_end, "gate opening")
    return None


def _bode_overlays(figures, test, overlay, with_extended) -> list:
    """Gain and phase of the sweep's responses against the frequency error: the test and
    each model's replay (the replays are driven by the recorded injected signal)."""
    d = test.disturbance
    n = test.number
    t = overlay.time_s
    if ("freq_dev", "measured") not in overlay.columns:
        return []
    error = -overlay.columns["freq_dev", "measured"]
    out = []
    for sig, what in BODE_SIGNALS:
        if (sig, "measured") not in overlay.columns:
            continue
        curves = []
        for key, label in (("measured", "Test"), *_models(overlay, sig, with_extended)):
            r = sweep_response(t, error, overlay.columns[sig, key], test.start_s, d.start_hz,
                               d.end_hz, d.sweep_duration_s)
            if not r.f_hz.size:
                continue
            if key == "measured":
                curves.append(BodeCurve(label, r.f_hz, r.gain, r.phase_deg, r.coherence,
                                        signal_color(sig), "-", sig))
            else:
                curves.append(BodeCurve(label, r.f_hz, r.gain, r.phase_deg, r.coherence,
                                        MODEL_COLORS[key], MODEL_DASHES[key], judged=False))
        if len(curves) < 2:
            continue
        out.append(figures.bode(
            f"fig-val-t{n}-bode-{sig.lower()}",
            f"Test #{n}. Test and simulations: frequency response of the {what} to the "
            "frequency error (gain and phase), logarithmic scale",
            curves))
    return out
