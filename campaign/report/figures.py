"""The report's figures: pure functions of arrays that return a matplotlib Figure.

Each function lays out one figure of the methodology (the figure numbers in the docstrings
are the methodology's) in the house style of :mod:`campaign.report.style`; none reads a file
or knows about a run. Every axis carries its quantity and unit: the curves are given in per
unit and drawn in the engineering unit of their :class:`Axis` (MW, mHz or Hz, % stroke, m),
with the per-unit scale on a secondary axis on the right. Long records are thinned for
drawing by a min-max envelope, which keeps every peak.

Legends are drawn above the axes, never over the data; each figure remembers the curves it
drew (:func:`campaign.report.style.record_curve`), which is its CSV.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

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


def characteristic(x_curve, curves: Sequence[tuple[str, np.ndarray, str, str]],
                   points: Sequence[tuple[str, np.ndarray, np.ndarray]], xlabel: str,
                   ylabel: str, x_per_pu: float = 1.0, y_per_pu: float = 1.0,
                   y_pu_label: str | None = None) -> Figure:
    """A steady-state characteristic (Figures 2-4): points, the polynomial, classical theory.

    Parameters
    ----------
    x_curve : array_like
        Abscissa of the curves [pu].
    curves : sequence of (label, y, colour, line style)
        The model curves (polynomial of Equations 8-10, classical theory) [pu].
    points : sequence of (label, x, y)
        Measured (or tabulated) points [pu].
    xlabel, ylabel : str
        The axes' labels, in the units of ``x_per_pu`` and ``y_per_pu`` (the engineering
        values of 1 pu: 100 % of the stroke, the rated flow in m3/s, the rated power in MW);
        ``y_pu_label`` (the per-unit base) is added to the ordinate's label.
    """
    with house_style():
        fig = new_figure(2.6, 4.6)
        ax = fig.subplots()
        xs = np.asarray(x_curve) * x_per_pu
        for label, y, color, style in curves:
            ys = np.asarray(y) * y_per_pu
            ax.plot(xs, ys, style, color=color, label=label)
            record_curve(fig, xs, ys, xlabel, f"{label}, {ylabel}")
        markers = ["o", "s", "^", "D"]
        for k, (label, x, y) in enumerate(points):
            px, py = np.asarray(x) * x_per_pu, np.asarray(y) * y_per_pu
            ax.plot(px, py, markers[k % len(markers)], mfc="none", mew=0.9,
                    color=[COLORS["test"], COLORS["second"], COLORS["load"]][k % 3], label=label)
            record_curve(fig, px, py, xlabel, f"{label}, {ylabel}")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_xlim(0, 1.02 * x_per_pu)
        ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
        if y_pu_label is not None and y_per_pu != 1.0:  # the base, beside the axis's unit
            ax.set_ylabel(f"{ylabel} {y_pu_label}")
        figure_legend(fig, [ax], min_entries=1)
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
        fig = new_figure(2.5, 4.6, right=0.62)
        ax = fig.subplots()
        o = np.asarray(opening_pu, dtype=float)
        s = np.clip(np.asarray(speed_pu_per_s, dtype=float), -closing_rate_pu_per_s,
                    opening_rate_pu_per_s)
        ax.plot(o, s, "-o" if tabulated else "-", color=COLORS["test"],
                label="valve curve" + ("" if tabulated else " (linear)"))
        record_curve(fig, o, s, "Distributing valve opening [pu]", "Servomotor speed [pu/s]")
        ax.axhline(opening_rate_pu_per_s, color=COLORS["mark"], ls="--", lw=0.7,
                   label=f"opening rate {opening_rate_pu_per_s:g} pu/s")
        ax.axhline(-closing_rate_pu_per_s, color=COLORS["classical"], ls="--", lw=0.7,
                   label=f"closing rate {closing_rate_pu_per_s:g} pu/s")
        ax.axhline(0, color="black", lw=0.4)
        ax.axvline(0, color="black", lw=0.4)
        ax.set_xlabel("Distributing valve opening [pu]")
        ax.set_ylabel("Servomotor speed [pu/s]")
        sec = ax.secondary_yaxis("right", functions=(lambda v: 100 * v, lambda v: v / 100))
        sec.set_ylabel("[% stroke/s]")
        sec.tick_params(labelsize=6.5, colors="#555555")
        figure_legend(fig, [ax], min_entries=1)
    return fig


__all__ = ["Axis", "BodeCurve", "Overlay", "Residual", "Series", "TEXT_WIDTH_IN",
           "MODEL_COLORS", "bode", "characteristic", "figure_legend", "filtered_view",
           "initial_level",
           "overlay_plot", "power_with_water_hammer", "residuals", "servo_characteristic",
           "stacked_time_plot", "thin", "time_plot"]
