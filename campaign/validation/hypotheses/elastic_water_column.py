"""An elastic water column: the penstock's pressure waves."""

from __future__ import annotations

import numpy as np

from ...model.extensions.elastic_water_column import ElasticWaterColumn, finest_segments
from .base import Hypothesis, Parameter, with_extension


def _start(plan):
    return 0.25


def apply(plan, v):
    """The column of travel time ``te`` in ``plan``, in at least 6 segments (a short
    penstock's sub-stepped: :func:`~campaign.model.extensions.elastic_water_column.substeps`)."""
    te = v["wave_travel_time_s"]
    segments = finest_segments(te, plan.simulation.step_s)
    return with_extension(plan, "elastic_water_column",
                          ElasticWaterColumn(wave_travel_time_s=float(te), segments=segments))


SIGNATURE_BAND = (0.6, 1.4)
"""The band around the column's first resonance 1/(4 Te) and its notch 1/(2 Te), as shares
of each, where its gain is judged against the record."""
MIN_COHERENCE = 0.8
GAIN_EVIDENCE_DB = 0.5
"""Around its resonance or notch the column's gain is closer to the record's than the rigid
model's by at least this much [dB] (the mean of the gain's absolute errors over the band)."""


def _gain_db(trace, test, signal, f_lo, f_hi):
    from ...analysis import frequency as fr

    s = trace.signals
    r = fr.sweep_response(trace.time_s, -s["freq_dev"], s[signal], test.start_s, f_lo, f_hi,
                          points_per_decade=40)
    return r.f_hz, 20 * np.log10(np.maximum(r.gain, 1e-12)), r.coherence


def plausible(plan, traces, values, tests):
    """A column's waves show in the sweep's gain: around its first resonance 1/(4 Te) or its
    notch 1/(2 Te), where the sweep reaches them, the recorded head's (or power's) gain must
    be closer to the column's than to the rigid model's by :data:`GAIN_EVIDENCE_DB`. A
    column fitted for the phase lag it adds below them (a recorder's filter reads so)
    predicts a peak and a notch the record does not have."""
    from ..replay import replay

    te = values["wave_travel_time_s"]
    column = apply(plan, values)
    judged = []
    for n in tests:
        test, tr = plan.test(n), traces[n]
        d = test.disturbance
        if d.kind != "frequency_sweep" or "freq_dev" not in tr.signals:
            continue
        signal = "head" if "head" in tr.signals else "TU_pelec"
        if signal not in tr.signals:
            continue
        bands = [(f * SIGNATURE_BAND[0], f * SIGNATURE_BAND[1]) for f in (0.25 / te, 0.5 / te)
                 if f * SIGNATURE_BAND[1] <= d.end_hz and f * SIGNATURE_BAND[0] >= d.start_hz]
        if not bands:
            continue
        rigid = replay(plan, test, tr)
        elastic = replay(column, column.test(n), tr)
        for lo, hi in bands:
            f, g_m, coh = _gain_db(tr, test, signal, lo, hi)
            _, g_r, _ = _gain_db(rigid, test, signal, lo, hi)
            _, g_e, _ = _gain_db(elastic, test, signal, lo, hi)
            ok = coh >= MIN_COHERENCE
            if ok.sum() < 3:
                continue
            e_rigid = float(np.mean(np.abs(g_r[ok] - g_m[ok])))
            e_column = float(np.mean(np.abs(g_e[ok] - g_m[ok])))
            judged.append((e_rigid - e_column, n, signal, 0.5 * (lo + hi), e_column, e_rigid))
    if not judged:
        return None
    best = max(judged)
    if best[0] >= GAIN_EVIDENCE_DB:
        return None
    _, n, signal, f, e_c, e_r = best
    return (f"its waves do not show in the record: around {f:.2f} Hz in Test #{n} the recorded "
            f"{signal}'s gain is {e_c:.1f} dB from the column's and {e_r:.1f} dB from the "
            f"rigid model's (needs {GAIN_EVIDENCE_DB:g} dB closer): a column fitted for the "
            "phase it adds below its resonance")


HYPOTHESIS = Hypothesis(
    "elastic_water_column",
    # a minimum of the misfit where each of the model's modes meets one of the plant's: a
    # grid of 32 points, 11 % apart (a valley is about 12 % wide), up to 1.5 s so that a 1 s
    # penstock is not at the range's edge
    (Parameter("wave_travel_time_s", 0.05, 1.5, _start, "wave travel time L/a",
               grid_points=32, neutral=0.0),),
    apply,
    "a resonance of power and head at 1/(4 Te) that the rigid column does not have",
    "the frequency sweep above 0.3 Hz (Test #2)",
    plausible=plausible,
)
