"""The steady-state characteristics' figures: the turbine's characteristics, points against
the polynomial and classical theory (:func:`characteristic`, Figures 2-4), and the
servomotor's speed against the distributing valve's opening (:func:`servo_characteristic`,
Figure 7).

Pure functions of arrays that return a matplotlib Figure, in the house style, with the
legend of :mod:`campaign.report.figures`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from .figures import figure_legend
from .style import COLORS, house_style, new_figure, record_curve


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


__all__ = ["characteristic", "servo_characteristic"]
