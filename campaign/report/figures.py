"""The report's figures: pure functions of arrays that return a matplotlib Figure.

Each function lays out one figure of the methodology (the figure numbers in the docstrings
are the methodology's) in the house style of :mod:`campaign.report.style`; none reads a file
or knows about a run. Every axis carries its quantity and unit: the curves are given in per
unit and drawn in the engineering unit of their :class:`Axis` (MW, mHz or Hz, % stroke, m),
with the per-unit scale on a secondary axis on the right. Long records are thinned for
drawing by a min-max envelope, which keeps every peak.

Legends are drawn above the axes, never over the data; each figure remembers the curves it
drew (:func:`campaign.report.style.record_curve`), which is its CSV.

This module holds the axes, curves and legends every figure shares, and the time plots; the
model-against-test figures (overlays with their residuals, Bode plots) are in
:mod:`campaign.report.comparison_plots`, the steady-state characteristics in
:mod:`campaign.report.characteristic_plots`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from .style import (
    COLORS,
    MODEL_COLORS,
    TEXT_WIDTH_IN,
    house_style,
    light,
    new_figure,
    record_curve,
    thin_indices,
)

TIME_LABEL = "Time [s]"
ZOOM_POINTS = 400
"""Most points drawn per curve of a zoom panel."""
PU_MARGIN_IN = 0.62
"""Right margin of a figure with a per-unit axis on the right [in]."""


@dataclass(frozen=True)
class Axis:
    """A vertical axis: its label in an engineering unit, how many of that unit 1 pu is, and
    the label of the per-unit scale drawn on the right (none when ``pu_label`` is None).

    The curves of a figure are in per unit; they are drawn multiplied by ``per_pu``.
    """

    label: str
    per_pu: float = 1.0
    pu_label: str | None = None

    @property
    def unit(self) -> str:
        """The unit in the label's brackets (``'MW'``), or ``''``."""
        return _unit_of(self.label)


def _unit_of(label: str) -> str:
    if "[" in label and label.endswith("]"):
        return label[label.rindex("[") + 1:-1]
    return ""


def _as_axis(a) -> Axis:
    return a if isinstance(a, Axis) else Axis(str(a))


@dataclass(frozen=True)
class Series:
    """One curve of a time plot [pu], named by ``signal`` (its bench name) when it is one."""

    label: str
    time_s: np.ndarray
    values: np.ndarray
    color: str | None = None
    style: str = "-"
    width: float | None = None
    signal: str | None = None
    alpha: float | None = None
    """Set (to the share of its colour kept) for a raw record drawn light behind its
    filtered trace: no entry in the legend."""


def thin(time_s, values, max_points: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Thin a curve for drawing: the min and max of each of ``max_points / 2`` buckets.

    Every extreme of the curve is kept (a peak never disappears); curves shorter than
    ``max_points`` are returned as they are.
    """
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    idx = thin_indices(y, max_points)
    return t[idx], y[idx]


def _window(ax, window: tuple[float, float] | None):
    if window is not None:
        ax.set_xlim(*window)


def _clip(t, y, window):
    t = np.asarray(t)
    y = np.asarray(y)
    if window is None:
        return t, y
    m = (t >= window[0] - 1e-9) & (t <= window[1] + 1e-9)
    return t[m], y[m]


def initial_level(time_s, values, start_s: float | None) -> float:
    """The level before the disturbance: the mean of the samples before ``start_s`` (the
    first sample when there are none) [the values' unit]."""
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(values, dtype=float)
    if start_s is None:
        return float(y[0])
    pre = t < start_s
    return float(np.mean(y[pre])) if pre.any() else float(y[0])


def _column(axis: Axis, s_label: str) -> str:
    quantity = axis.label.rsplit(" [", 1)[0]
    unit = axis.unit
    return f"{quantity}: {s_label}" + (f" [{unit}]" if unit else "")


def _plot_series(ax, series: Sequence[Series], window=None, axis: Axis | None = None,
                 record: bool = True, points: int | None = None, offsets=None):
    """Draw the curves (in ``axis``' unit); record them for the CSV unless ``record`` is
    False (a zoom panel repeats curves drawn already)."""
    axis = axis or Axis("")
    fig = ax.figure
    for i, s in enumerate(series):
        t_all, y_all = _clip(s.time_s, s.values, window)
        off = 0.0 if offsets is None else offsets[i]
        y_all = (np.asarray(y_all, dtype=float) - off) * axis.per_pu
        idx = thin_indices(y_all, points)
        t, y = t_all[idx], y_all[idx]
        raw = s.alpha is not None  # a raw record behind its filtered trace: no legend entry
        label = "_" + s.label if raw else s.label
        # within the autoscaled limits: no clip path (cheaper to draw in the PDF)
        (line,) = ax.plot(t, y, s.style, label=label, color=s.color, lw=s.width,
                          clip_on=False, zorder=1.5 if raw else 2)
        if s.signal is not None:
            line.set_gid(f"signal-{s.signal}-{id(line):x}")
        if record:  # the whole curve: the CSV keeps what any of its curves drew
            record_curve(fig, t_all, y_all, TIME_LABEL, _column(axis, s.label))


def _pu_axis(ax, axis: Axis):
    """The per-unit scale on the right of ``ax`` (none for an axis in pu)."""
    if axis.pu_label is None or axis.per_pu == 1.0:
        return None
    k = axis.per_pu
    sec = ax.secondary_yaxis("right", functions=(lambda v: v / k, lambda v: v * k))
    sec.set_ylabel(axis.pu_label)
    sec.tick_params(labelsize=6.5, colors="#555555")
    sec.yaxis.label.set_color("#555555")
    return sec


def _margins(axis_list) -> dict:
    """The right margin: room for a per-unit scale when any axis has one."""
    if any(a.pu_label is not None and a.per_pu != 1.0 for a in axis_list):
        return {"right": PU_MARGIN_IN}
    return {}


def _disturbance_line(ax, start_s):
    if start_s is not None:
        ax.axvline(start_s, color=COLORS["load"], lw=0.6, ls=":", zorder=0)


def few_ticks(fig: Figure) -> None:
    """At most 5 labelled ticks on a linear vertical axis and 7 on a linear time axis (3 on
    a small residual panel): enough to read, and ticks are most of a figure's drawing
    time."""
    from matplotlib.ticker import MaxNLocator

    for ax in fig.axes:
        if not ax.axison:
            continue
        w, h = fig.get_size_inches()
        small = ax.get_position().height * h < 1.1
        narrow = ax.get_position().width * w < 2.8
        if ax.get_yscale() == "linear":
            ax.yaxis.set_major_locator(MaxNLocator(nbins=3 if small else 5))
        if ax.get_xscale() == "linear":
            ax.xaxis.set_major_locator(MaxNLocator(nbins=4 if narrow else 7))


def figure_legend(fig: Figure, axes, min_entries: int = 2) -> None:
    """One legend for the figure, in rows above its axes (never over the data): the entries
    of every axis, each label once. The figure grows by the legend's height, so the axes
    keep their size. None when fewer than ``min_entries`` entries. Called last, it sets the
    ticks too (:func:`few_ticks`)."""
    few_ticks(fig)
    handles, labels = [], []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    if len(labels) < min_entries:
        return
    w, h = fig.get_size_inches()
    pars = fig.subplotpars
    avail = (pars.right - pars.left) * w
    entry = max(0.055 * len(lab) + 0.42 for lab in labels)  # 7 pt text, its line
    ncols = max(1, min(len(labels), int(avail // entry)))
    rows = math.ceil(len(labels) / ncols)
    titled = any(ax.get_title(loc="left") for ax in fig.axes)
    extra = 0.17 * rows + 0.1 + (0.2 if titled else 0.0)
    top_in = (1 - pars.top) * h
    bottom_in = pars.bottom * h
    fig.set_size_inches(w, h + extra)
    fig.subplots_adjust(top=1 - (top_in + extra) / (h + extra), bottom=bottom_in / (h + extra))
    fig.legend(handles, labels, loc="lower left", ncols=ncols,
               bbox_to_anchor=(pars.left, 1 - (top_in + extra - 0.06 - (0.2 if titled else 0.0))
                               / (h + extra)),
               bbox_transform=fig.transFigure, borderpad=0.3, handletextpad=0.5)


def filtered_view(series: Sequence[Series], filter_of: Callable | None):
    """The curves of a record's long view and of its zoom: with ``filter_of`` (the
    methodology's Butterworth view), each signal's record filtered with its raw trace light
    behind, and the raw record in the zoom (a filter smooths the jump and the water hammer
    the zoom is for); the curves as they are without it, and for a curve that is no
    signal's record."""
    if filter_of is None:
        return list(series), list(series)
    main, zoom = [], []
    for s in series:
        if s.signal is None:
            main.append(s)
            zoom.append(s)
            continue
        main.append(Series(f"{s.label}, raw", s.time_s, s.values,
                           light(s.color or COLORS["test"]), "-", 0.6, s.signal, 1.0))
        main.append(Series(s.label, s.time_s, filter_of(np.asarray(s.values, dtype=float)),
                           s.color, s.style, s.width, s.signal))
        zoom.append(Series(s.label, s.time_s, s.values, s.color, s.style, 0.8, s.signal))
    return main, zoom


def _zoom_panel(ax, series, axis, zoom, start_s, offsets=None):
    """The zoom panel: the curves over ``zoom`` = (from [s], to [s], title)."""
    t0, t1, title = zoom
    _disturbance_line(ax, start_s)
    _plot_series(ax, series, (t0, t1), axis, record=False, points=ZOOM_POINTS,
                 offsets=offsets)
    ax.set_xlim(t0, t1)
    ax.set_title(title, loc="left", fontsize=7.5)
    ax.set_xlabel(TIME_LABEL)


def time_plot(series: Sequence[Series], ylabel, start_s: float | None = None,
              window: tuple[float, float] | None = None, height_in: float = 2.4,
              hlines: Sequence[tuple[float, str]] = (),
              zoom: tuple[float, float, str] | None = None,
              filter_of: Callable | None = None) -> Figure:
    """Signals against time on one axis (the common layout of Figures 8, 10, 12, 15-20).

    Parameters
    ----------
    series : sequence of Series
        The curves [pu].
    ylabel : Axis or str
        The vertical axis: quantity, engineering unit and its per-unit scale (a str is an
        axis in per unit, e.g. "Frequency deviation [pu]").
    start_s : float, optional
        The disturbance, drawn as a dotted vertical line [s].
    window : (float, float), optional
        Time range shown [s].
    hlines : sequence of (value [pu], label)
        Horizontal reference lines (limits, settings).
    zoom : (float, float, str), optional
        A zoom panel on the right over (from [s], to [s]), with its title: where a verdict
        is made (the PID's jump, the gate's first opening).
    filter_of : callable, optional
        The filter of a noisy record (:func:`filtered_view`).
    """
    axis = _as_axis(ylabel)
    series, zoomed = filtered_view(series, filter_of)
    with house_style():
        fig = new_figure(height_in, **_margins([axis]))
        if zoom is None:
            axes = [fig.subplots()]
        else:
            axes = list(fig.subplots(1, 2, width_ratios=[1.7, 1]))
        for ax in axes:
            _disturbance_line(ax, start_s)
            for value, label in hlines:
                ax.axhline(value * axis.per_pu, color=COLORS["mark"], lw=0.7, ls="--",
                           label=label or "_nolegend_")
        _plot_series(axes[0], series, window, axis)
        axes[0].set_xlabel(TIME_LABEL)
        axes[0].set_ylabel(axis.label)
        _window(axes[0], window)
        if zoom is not None:
            _zoom_panel(axes[1], zoomed, axis, zoom, start_s)
            if hlines:
                axes[1].autoscale(axis="y")
        _pu_axis(axes[-1], axis)
        figure_legend(fig, axes)
    return fig


def power_with_water_hammer(series: Sequence[Series], start_s: float, hammer: dict | None,
                            window: tuple[float, float] | None = None,
                            zoom_s: float = 8.0, ylabel="Power [pu]",
                            filter_of: Callable | None = None) -> Figure:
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
    ylabel : Axis or str
        The power's axis (MW, pu on the right).
    filter_of : callable, optional
        The filter of a noisy record (:func:`filtered_view`).
    """
    axis = _as_axis(ylabel)
    main, zoomed = filtered_view(series, filter_of)
    with house_style():
        fig = new_figure(2.5, top=0.3, **_margins([axis]))
        ax_full, ax_zoom = fig.subplots(1, 2, width_ratios=[1.5, 1])
        _disturbance_line(ax_full, start_s)
        _plot_series(ax_full, main, window, axis)
        _window(ax_full, window)
        _zoom_panel(ax_zoom, zoomed, axis, (start_s - 0.5, start_s + zoom_s,
                                            f"First {zoom_s:g} s: water hammer"), start_s)
        ax_full.set_ylabel(axis.label)
        ax_full.set_xlabel(TIME_LABEL)
        if hammer and hammer.get("depth_pu") and series:
            first = series[0]
            t = np.asarray(first.time_s)
            y = np.asarray(first.values) * axis.per_pu
            t_ext = start_s + float(hammer.get("time_to_extreme_s") or 0.0)
            y_ext = float(np.interp(t_ext, t, y))
            y0 = float(np.interp(start_s, t, y))
            ax_zoom.plot([t_ext], [y_ext], "o", color=COLORS["mark"], ms=4, zorder=5)
            ax_zoom.axhline(y0, color=COLORS["mark"], lw=0.5, ls="--")
            depth = float(hammer["depth_pu"])
            size = f"{depth * axis.per_pu:+.3g} {axis.unit}, " if axis.per_pu != 1 else ""
            ax_zoom.annotate(
                f"water hammer\n{size}{100 * depth:+.1f} %, "
                f"{float(hammer.get('duration_s') or 0):.1f} s",
                # in the corner the record leaves empty: it rises after a dip, falls after
                # a rise
                xy=(t_ext, y_ext), xytext=(0.97, 0.08 if depth < 0 else 0.92),
                textcoords="axes fraction", ha="right", va="bottom" if depth < 0 else "top",
                color=COLORS["mark"], fontsize=7,
                arrowprops={"arrowstyle": "->", "color": COLORS["mark"], "lw": 0.7},
                bbox={"boxstyle": "square,pad=0.15", "fc": "white", "ec": "none"},
            )
        _pu_axis(ax_zoom, axis)
        figure_legend(fig, [ax_full])
    return fig


def stacked_time_plot(panels: Sequence[tuple[Sequence[Series], object]], start_s=None,
                      window=None, marks: Sequence[tuple[float, str]] = (),
                      height_in: float = 3.4, filter_of: Callable | None = None) -> Figure:
    """Several time plots sharing the time axis (gate and power of a gate ramp).

    Parameters
    ----------
    panels : sequence of (series, Axis or str)
        One axis each, top to bottom.
    marks : sequence of (time_s, label)
        Instants marked on every panel (the gate's and the power's first movements), each
        with its own dash and an entry of the legend (labels never overlap).
    filter_of : callable, optional
        The filter of a noisy record (:func:`filtered_view`).
    """
    dashes = ["--", "-.", ":"]
    with house_style():
        fig = new_figure(height_in, **_margins([_as_axis(a) for _, a in panels]))
        axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
        for ax, (series, ylabel) in zip(axes, panels, strict=True):
            axis = _as_axis(ylabel)
            _disturbance_line(ax, start_s)
            _plot_series(ax, filtered_view(series, filter_of)[0], window, axis)
            for k, (t_mark, label) in enumerate(marks):
                ax.axvline(t_mark, color=COLORS["mark"], lw=0.8, ls=dashes[k % len(dashes)],
                           label=label)
            ax.set_ylabel(axis.label)
            _pu_axis(ax, axis)
        _window(axes[-1], window)
        axes[-1].set_xlabel(TIME_LABEL)
        figure_legend(fig, axes)
    return fig


__all__ = ["Axis", "Series", "TEXT_WIDTH_IN", "MODEL_COLORS", "figure_legend",
           "filtered_view", "initial_level", "power_with_water_hammer", "stacked_time_plot",
           "thin", "time_plot"]
