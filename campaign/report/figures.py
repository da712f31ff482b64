"""The report's figures: pure functions of arrays that return a matplotlib Figure.

Each function lays out one figure of the methodology (the figure numbers in the docstrings
are the methodology's) in the house style of :mod:`campaign.report.style`; none reads a file
or knows about a run. Every axis carries its quantity and unit ("Time [s]", "Frequency
deviation [pu]"). Long records are thinned for drawing by a min-max envelope, which keeps
every peak.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from .style import COLORS, house_style, new_figure

TIME_LABEL = "Time [s]"
MAX_POINTS = 2400
"""Most points drawn per curve (min-max envelope beyond)."""


@dataclass(frozen=True)
class Series:
    """One curve of a time plot."""

    label: str
    time_s: np.ndarray
    values: np.ndarray
    color: str | None = None
    style: str = "-"
    width: float | None = None


def thin(time_s, values, max_points: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Thin a curve for drawing: the min and max of each of ``max_points / 2`` buckets.

    Every extreme of the curve is kept (a peak never disappears); curves shorter than
    ``max_points`` are returned as they are.
    """
    max_points = max_points or MAX_POINTS
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    n = t.size
    if n <= max_points:
        return t, y
    k = int(np.ceil(n / (max_points // 2)))  # samples per bucket
    rows = int(np.ceil(n / k))
    padded = np.empty(rows * k)
    padded[:n] = y
    padded[n:] = y[-1]
    block = padded.reshape(rows, k)
    base = np.arange(rows) * k
    i_min = base + np.argmin(block, axis=1)
    i_max = base + np.argmax(block, axis=1)
    idx = np.column_stack([np.minimum(i_min, i_max), np.maximum(i_min, i_max)]).ravel()
    idx = np.unique(np.minimum(idx, n - 1))
    return t[idx], y[idx]


def _window(ax, window: tuple[float, float] | None):
    if window is not None:
        ax.set_xlim(*window)


def _clip(s: Series, window):
    if window is None:
        return s.time_s, s.values
    t = np.asarray(s.time_s)
    m = (t >= window[0] - 1e-9) & (t <= window[1] + 1e-9)
    return t[m], np.asarray(s.values)[m]


def _plot_series(ax, series: Sequence[Series], window=None):
    for s in series:
        t, y = thin(*_clip(s, window))
        # within the autoscaled limits: no clip path (cheaper to draw in the PDF)
        ax.plot(t, y, s.style, label=s.label, color=s.color, lw=s.width, clip_on=False)


def _disturbance_line(ax, start_s):
    if start_s is not None:
        ax.axvline(start_s, color=COLORS["load"], lw=0.6, ls=":", zorder=0)


def _legend(ax, series):
    if len(series) > 1:
        ax.legend(loc="best")


def time_plot(series: Sequence[Series], ylabel: str, start_s: float | None = None,
              window: tuple[float, float] | None = None, height_in: float = 2.5,
              hlines: Sequence[tuple[float, str]] = ()) -> Figure:
    """Signals against time on one axis (the common layout of Figures 8, 10, 12, 15-20).

    Parameters
    ----------
    series : sequence of Series
        The curves.
    ylabel : str
        Quantity and unit of the vertical axis, e.g. "Frequency deviation [pu]".
    start_s : float, optional
        The disturbance, drawn as a dotted vertical line [s].
    window : (float, float), optional
        Time range shown [s].
    hlines : sequence of (value, label)
        Horizontal reference lines (limits, settings).
    """
    with house_style():
        fig = new_figure(height_in)
        ax = fig.subplots()
        _disturbance_line(ax, start_s)
        for value, label in hlines:
            ax.axhline(value, color=COLORS["mark"], lw=0.7, ls="--", label=label or "_nolegend_")
        _plot_series(ax, series, window)
        ax.set_xlabel(TIME_LABEL)
        ax.set_ylabel(ylabel)
        _window(ax, window)
        _legend(ax, series)
    return fig


def power_with_water_hammer(series: Sequence[Series], start_s: float, hammer: dict | None,
                            window: tuple[float, float] | None = None,
                            zoom_s: float = 8.0, ylabel: str = "Power [pu]") -> Figure:
    """Power after a gate movement, the water hammer marked (Figure 9).

    Two panels: the record (left) and the first ``zoom_s`` seconds after the disturbance
    (right), where the initial move against the gate is marked with its depth.

    Parameters
    ----------
    series : sequence of Series
        ``TU_pelec``, ``TU_pmec``... in pu.
    start_s : float
        The disturbance [s].
    hammer : dict, optional
        The analysis' water hammer of the first series: ``depth_pu`` (signed),
        ``time_to_extreme_s``, ``duration_s``; none marked if absent or zero.
    """
    with house_style():
        fig = new_figure(2.6, top=0.3)
        ax_full, ax_zoom = fig.subplots(1, 2, width_ratios=[1.5, 1])
        for ax in (ax_full, ax_zoom):
            _disturbance_line(ax, start_s)
        _plot_series(ax_full, series, window)
        _window(ax_full, window)
        zoom = (start_s - 0.5, start_s + zoom_s)
        _plot_series(ax_zoom, series, zoom)
        ax_zoom.set_xlim(*zoom)
        ax_full.set_ylabel(ylabel)
        ax_zoom.set_ylabel(ylabel)
        ax_full.set_xlabel(TIME_LABEL)
        ax_zoom.set_xlabel(TIME_LABEL)
        ax_zoom.set_title(f"First {zoom_s:g} s", loc="left")
        if hammer and hammer.get("depth_pu") and series:
            first = series[0]
            t = np.asarray(first.time_s)
            y = np.asarray(first.values)
            t_ext = start_s + float(hammer.get("time_to_extreme_s") or 0.0)
            y_ext = float(np.interp(t_ext, t, y))
            y0 = float(np.interp(start_s, t, y))
            ax_zoom.plot([t_ext], [y_ext], "o", color=COLORS["mark"], ms=4, zorder=5)
            ax_zoom.axhline(y0, color=COLORS["mark"], lw=0.5, ls="--")
            depth = float(hammer["depth_pu"])
            ax_zoom.annotate(
                f"water hammer\n{100 * depth:+.1f} %, {float(hammer.get('duration_s') or 0):.1f} s",
                xy=(t_ext, y_ext), xytext=(0.45, 0.15 if depth < 0 else 0.8),
                textcoords="axes fraction", color=COLORS["mark"], fontsize=7,
                arrowprops={"arrowstyle": "->", "color": COLORS["mark"], "lw": 0.7},
            )
        _legend(ax_full, series)
    return fig


def stacked_time_plot(panels: Sequence[tuple[Sequence[Series], str]], start_s=None,
                      window=None, marks: Sequence[tuple[float, str]] = (),
                      height_in: float = 3.4) -> Figure:
    """Several time plots sharing the time axis (gate and power of a gate ramp).

    Parameters
    ----------
    panels : sequence of (series, ylabel)
        One axis each, top to bottom.
    marks : sequence of (time_s, label)
        Instants marked on every panel (the gate's and the power's first movements).
    """
    with house_style():
        fig = new_figure(height_in)
        axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
        for ax, (series, ylabel) in zip(axes, panels, strict=True):
            _disturbance_line(ax, start_s)
            _plot_series(ax, series, window)
            for t_mark, _label in marks:
                ax.axvline(t_mark, color=COLORS["mark"], lw=0.7, ls="--")
            ax.set_ylabel(ylabel)
            _legend(ax, series)
        for t_mark, label in marks:
            axes[0].annotate(label, xy=(t_mark, 1.0), xycoords=("data", "axes fraction"),
                             xytext=(3, -10), textcoords="offset points", fontsize=7,
                             color=COLORS["mark"])
        _window(axes[-1], window)
        axes[-1].set_xlabel(TIME_LABEL)
    return fig


@dataclass(frozen=True)
class BodeCurve:
    """One measured frequency response for :func:`bode`."""

    label: str
    f_hz: np.ndarray
    gain: np.ndarray
    phase_deg: np.ndarray
    coherence: np.ndarray
    color: str | None = None


def bode(curves: Sequence[BodeCurve], resonance_hz: float | None = None,
         min_coherence: float = 0.9, gain_unit: str = "pu/pu") -> Figure:
    """Gain [dB] and phase [deg] against frequency on a logarithmic axis (Figure 11).

    Points whose coherence is below ``min_coherence`` are drawn grey: the analysis does not
    trust them. The resonance, when given, is marked on both panels.
    """
    with house_style():
        fig = new_figure(4.2)
        ax_g, ax_p = fig.subplots(2, 1, sharex=True)
        for c in curves:
            f = np.asarray(c.f_hz)
            g = 20 * np.log10(np.maximum(np.asarray(c.gain), 1e-12))
            p = np.asarray(c.phase_deg)
            ok = np.asarray(c.coherence) >= min_coherence
            (line,) = ax_g.semilogx(f, np.where(ok, g, np.nan), "-", color=c.color, label=c.label)
            ax_p.semilogx(f, np.where(ok, p, np.nan), "-", color=line.get_color())
            if (~ok).any():
                ax_g.semilogx(f[~ok], g[~ok], ".", color=COLORS["grey"], ms=3)
                ax_p.semilogx(f[~ok], p[~ok], ".", color=COLORS["grey"], ms=3)
        if any((np.asarray(c.coherence) < min_coherence).any() for c in curves):
            ax_g.plot([], [], ".", color=COLORS["grey"], label=f"coherence < {min_coherence:g}")
        if resonance_hz is not None and np.isfinite(resonance_hz):
            for ax in (ax_g, ax_p):
                ax.axvline(resonance_hz, color=COLORS["mark"], lw=0.8, ls="--")
            ax_g.annotate(f"resonance {resonance_hz:.2f} Hz", xy=(resonance_hz, 1.0),
                          xycoords=("data", "axes fraction"), xytext=(4, -10),
                          textcoords="offset points", color=COLORS["mark"], fontsize=7)
        ax_g.set_ylabel(f"Gain [dB, {gain_unit}]")
        ax_p.set_ylabel("Phase [deg]")
        ax_p.set_xlabel("Frequency [Hz]")
        ax_g.legend(loc="lower left", ncols=2)
    return fig


def characteristic(x_curve, curves: Sequence[tuple[str, np.ndarray, str, str]],
                   points: Sequence[tuple[str, np.ndarray, np.ndarray]], xlabel: str,
                   ylabel: str) -> Figure:
    """A steady-state characteristic (Figures 2-4): points, the polynomial, classical theory.

    Parameters
    ----------
    x_curve : array_like
        Abscissa of the curves [pu].
    curves : sequence of (label, y, colour, line style)
        The model curves (polynomial of Equations 8-10, classical theory).
    points : sequence of (label, x, y)
        Measured (or tabulated) points.
    """
    with house_style():
        fig = new_figure(2.7, 4.6)
        ax = fig.subplots()
        for label, y, color, style in curves:
            ax.plot(x_curve, y, style, color=color, label=label)
        markers = ["o", "s", "^", "D"]
        for k, (label, x, y) in enumerate(points):
            ax.plot(x, y, markers[k % len(markers)], mfc="none", mew=0.9,
                    color=[COLORS["test"], COLORS["second"], COLORS["load"]][k % 3], label=label)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_xlim(0, 1.02)
        ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
        ax.legend(loc="upper left")
    return fig


def servo_characteristic(opening_pu, speed_pu_per_s, opening_rate_pu_per_s: float,
                         closing_rate_pu_per_s: float, tabulated: bool) -> Figure:
    """Servomotor speed against the distributing valve's opening (Figure 7).

    Parameters
    ----------
    opening_pu, speed_pu_per_s : array_like
        The valve curve (the plan's table, or the linear valve).
    opening_rate_pu_per_s, closing_rate_pu_per_s : float
        The servomotor's rate limits, drawn as horizontal lines [pu/s].
    tabulated : bool
        Whether the curve is the plan's table (points marked) or the linear default.
    """
    with house_style():
        fig = new_figure(2.6, 4.6)
        ax = fig.subplots()
        o = np.asarray(opening_pu, dtype=float)
        s = np.clip(np.asarray(speed_pu_per_s, dtype=float), -closing_rate_pu_per_s,
                    opening_rate_pu_per_s)
        ax.plot(o, s, "-o" if tabulated else "-", color=COLORS["test"],
                label="valve curve" + ("" if tabulated else " (linear)"))
        ax.axhline(opening_rate_pu_per_s, color=COLORS["mark"], ls="--", lw=0.7,
                   label=f"opening rate {opening_rate_pu_per_s:g} pu/s")
        ax.axhline(-closing_rate_pu_per_s, color=COLORS["classical"], ls="--", lw=0.7,
                   label=f"closing rate {closing_rate_pu_per_s:g} pu/s")
        ax.axhline(0, color="black", lw=0.4)
        ax.axvline(0, color="black", lw=0.4)
        ax.set_xlabel("Distributing valve opening [pu]")
        ax.set_ylabel("Servomotor speed [pu/s]")
        ax.legend(loc="upper left")
    return fig
