"""The model-against-test figures: a record against its models' curves with the residuals
beneath (:func:`overlay_plot`, Figures 18-20 and the validation's overlays), and the
frequency responses, measured and the models', as gain and phase (:func:`bode`, Figure 11).

Pure functions of arrays that return a matplotlib Figure, in the house style and with the
axes, thinning and legends of :mod:`campaign.report.figures`, whose helpers they use.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from matplotlib.figure import Figure

from .figures import (
    TIME_LABEL,
    Axis,
    Series,
    _as_axis,
    _clip,
    _column,
    _disturbance_line,
    _margins,
    _plot_series,
    _pu_axis,
    _window,
    _zoom_panel,
    figure_legend,
    initial_level,
)
from .style import COLORS, house_style, light, new_figure, record_curve, thin_indices


@dataclass(frozen=True)
class Overlay:
    """A record against its models, for :func:`overlay_plot` (every curve in pu).

    Attributes
    ----------
    measured : Series
        The record as it is; drawn light behind ``filtered`` when there is one.
    models : sequence of Series
        The models' curves (their colour and dash are the model's).
    filtered : Series, optional
        The record filtered (the methodology's Butterworth view).
    residual : bool
        Whether the residuals (record − model) are drawn in the panel below.
    filter : callable, optional
        The filter that made ``filtered`` (a function of the values on the record's
        samples): the residuals are filtered by it (the record and the model seen alike),
        and left blank within its ``edge_s`` attribute [s] of the record's ends.
    """

    measured: Series
    models: Sequence[Series] = ()
    filtered: Series | None = None
    residual: bool = True
    filter: Callable | None = None


@dataclass(frozen=True)
class Residual:
    """One residual curve of an :class:`Overlay`: the record (filtered if it is) less one
    model, on the record's samples [pu]."""

    label: str
    time_s: np.ndarray
    values: np.ndarray
    color: str | None = None
    style: str = "-"


def residuals(o: Overlay, deviation_start_s: float | None = None) -> list[Residual]:
    """The residuals of an overlay: the record less each model, the model interpolated on
    the record's samples, filtered by the overlay's filter when it has one (the filtered
    record less the filtered model: noise removed, and no filter artefact at a step) [pu].
    With ``deviation_start_s``, each curve less its level before the disturbance first (the
    residual of the changes)."""
    ref = o.measured
    t = np.asarray(ref.time_s, dtype=float)
    y = np.asarray(ref.values, dtype=float)
    if deviation_start_s is not None:
        y = y - initial_level(t, y, deviation_start_s)
    out = []
    for m in o.models:
        tm = np.asarray(m.time_s, dtype=float)
        ym = np.asarray(m.values, dtype=float)
        if deviation_start_s is not None:
            ym = ym - initial_level(tm, ym, deviation_start_s)
        inside = (t >= tm[0] - 1e-9) & (t <= tm[-1] + 1e-9)
        r = np.full_like(y, np.nan)
        r[inside] = y[inside] - np.interp(t[inside], tm, ym)
        if o.filter is not None and inside.all():
            r = np.asarray(o.filter(r), dtype=float)
            edge = getattr(o.filter, "edge_s", 0.0)  # the padding's reach: not the record's
            r[(t < t[0] + edge) | (t > t[-1] - edge)] = np.nan
        out.append(Residual(f"{ref.label.split(',')[0]} − {m.label}", t, r, m.color, m.style))
    return out


def overlay_plot(overlays: Sequence[Overlay], ylabel, start_s: float | None = None,
                 window: tuple[float, float] | None = None,
                 zoom: tuple[float, float, str] | None = None, deviation: bool = False,
                 height_in: float = 2.3, residual_height_in: float = 0.95) -> Figure:
    """Records against their models (Figures 18-20, the validation's overlays): the record
    filtered with the raw trace light behind, the models, and a panel of the residuals
    (record − model) beneath.

    Parameters
    ----------
    overlays : sequence of Overlay
        The records of one quantity (the mechanical power and the load...), each with its
        models.
    ylabel : Axis or str
        The quantity's axis ("Gate stroke change [%]", pu on the right).
    deviation : bool
        Draw each curve less its level before the disturbance (``start_s``): an offset of the
        initial level (a classical model's stroke) then hides no dynamics.
    zoom : (float, float, str), optional
        A zoom panel on the right over (from [s], to [s]) with its title (the water hammer).
    """
    axis = _as_axis(ylabel)
    res_axis = Axis(f"Residual [{axis.unit}]" if axis.unit else "Residual", axis.per_pu, None)
    dev = start_s if deviation else None
    with_res = any(o.residual and o.models for o in overlays)
    curves: list[Series] = []
    zoomed: list[Series] = []  # the zoom shows the raw record: a filter smooths the verdicts
    for o in overlays:
        raw = o.measured
        if o.filtered is not None:
            curves.append(Series(raw.label, raw.time_s, raw.values,
                                 light(raw.color or COLORS["test"]), "-", 0.6, raw.signal, 1.0))
            curves.append(o.filtered)
            zoomed.append(Series(raw.label, raw.time_s, raw.values, raw.color, "-", 0.8,
                                 raw.signal))
        else:
            curves.append(raw)
            zoomed.append(raw)
        curves.extend(o.models)
        zoomed.extend(o.models)
    offsets = ([initial_level(c.time_s, c.values, dev) for c in curves]
               if dev is not None else None)
    zoom_offsets = ([initial_level(c.time_s, c.values, dev) for c in zoomed]
                    if dev is not None else None)
    res = [r for o in overlays if o.residual for r in residuals(o, dev)]
    res_series = [Series(r.label, r.time_s, r.values, r.color, r.style, None) for r in res]
    with house_style():
        rows = 2 if with_res else 1
        total = height_in + (residual_height_in if with_res else 0.0)
        fig = new_figure(total, **_margins([axis]))
        ratios = [height_in, residual_height_in] if with_res else [1]
        grid = fig.add_gridspec(rows, 2 if zoom else 1, height_ratios=ratios,
                                width_ratios=[1.7, 1] if zoom else None,
                                hspace=0.12 * rows)
        ax = fig.add_subplot(grid[0, 0])
        _disturbance_line(ax, start_s)
        _plot_series(ax, curves, window, axis, offsets=offsets)
        ax.set_ylabel(axis.label)
        _window(ax, window)
        main_axes = [ax]
        if with_res:
            ax_r = fig.add_subplot(grid[1, 0], sharex=ax)
            ax.tick_params(labelbottom=False)
            _disturbance_line(ax_r, start_s)
            ax_r.axhline(0.0, color="black", lw=0.5)
            for s in res_series:
                s = Series("_" + s.label, s.time_s, s.values, s.color, s.style)
                t_all, y_all = _clip(s.time_s, s.values, window)
                y_all = np.asarray(y_all, dtype=float) * axis.per_pu
                idx = thin_indices(np.nan_to_num(y_all))
                ax_r.plot(t_all[idx], y_all[idx], s.style, color=s.color, clip_on=False,
                          label=s.label)
                record_curve(fig, t_all, y_all, TIME_LABEL, _column(res_axis, s.label[1:]))
            ax_r.set_ylabel(res_axis.label)
            ax_r.set_xlabel(TIME_LABEL)
            _window(ax_r, window)
        else:
            ax.set_xlabel(TIME_LABEL)
        if zoom is not None:
            az = fig.add_subplot(grid[0, 1])
            _zoom_panel(az, zoomed, axis, zoom, start_s, zoom_offsets)
            _pu_axis(az, axis)
        else:
            _pu_axis(ax, axis)
        figure_legend(fig, main_axes)
    return fig


@dataclass(frozen=True)
class BodeCurve:
    """One frequency response for :func:`bode` (measured, or a model's)."""

    label: str
    f_hz: np.ndarray
    gain: np.ndarray
    phase_deg: np.ndarray
    coherence: np.ndarray
    color: str | None = None
    style: str = "-"
    signal: str | None = None
    judged: bool = field(default=True)
    """Whether its points of low coherence are greyed (a measurement's; a model's are not)."""


def bode(curves: Sequence[BodeCurve], resonance_hz: float | None = None,
         min_coherence: float = 0.9, gain_unit: str = "pu/pu") -> Figure:
    """Gain [dB] and phase [deg] against frequency on a logarithmic axis (Figure 11).

    Points of a measured curve whose coherence is below ``min_coherence`` are drawn grey:
    the analysis does not trust them. The resonance, when given, is marked on both panels.
    """
    with house_style():
        fig = new_figure(3.9)
        ax_g, ax_p = fig.subplots(2, 1, sharex=True)
        low = False
        for c in curves:
            f = np.asarray(c.f_hz)
            g = 20 * np.log10(np.maximum(np.asarray(c.gain), 1e-12))
            p = np.asarray(c.phase_deg)
            ok = (np.asarray(c.coherence) >= min_coherence) if c.judged else np.ones(f.size, bool)
            (line,) = ax_g.semilogx(f, np.where(ok, g, np.nan), c.style, color=c.color,
                                    label=c.label)
            ax_p.semilogx(f, np.where(ok, p, np.nan), c.style, color=line.get_color())
            if c.signal is not None:
                line.set_gid(f"signal-{c.signal}-{id(line):x}")
            if (~ok).any():
                low = True
                ax_g.semilogx(f[~ok], g[~ok], ".", color=COLORS["grey"], ms=3)
                ax_p.semilogx(f[~ok], p[~ok], ".", color=COLORS["grey"], ms=3)
            record_curve(fig, f, g, "Frequency [Hz]", f"{c.label}: gain [dB, {gain_unit}]")
            record_curve(fig, f, p, "Frequency [Hz]", f"{c.label}: phase [deg]")
            if c.judged:
                record_curve(fig, f, np.asarray(c.coherence), "Frequency [Hz]",
                             f"{c.label}: coherence [-]")
        if low:
            ax_g.plot([], [], ".", color=COLORS["grey"], label=f"coherence < {min_coherence:g}")
        if resonance_hz is not None and np.isfinite(resonance_hz):
            for ax in (ax_g, ax_p):
                ax.axvline(resonance_hz, color=COLORS["mark"], lw=0.8, ls="--",
                           label=f"resonance {resonance_hz:.2f} Hz" if ax is ax_g else None)
        ax_g.set_ylabel(f"Gain [dB, {gain_unit}]")
        ax_p.set_ylabel("Phase [deg]")
        ax_p.set_xlabel("Frequency [Hz]")
        figure_legend(fig, [ax_g], min_entries=1)
    return fig


__all__ = ["BodeCurve", "Overlay", "Residual", "bode", "overlay_plot", "residuals"]
