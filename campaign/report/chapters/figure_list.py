"""The report's figure list: the one place where the chapters ask for a figure.

A chapter never draws: it adds a :class:`FigureJob` to the :class:`FigureList` with the
data the figure shows, through the method named after the drawing function of
:mod:`campaign.report.figures`, :mod:`campaign.report.comparison_plots`,
:mod:`campaign.report.characteristic_plots` or :mod:`campaign.report.diagrams` that will draw
it. The renderer (:func:`campaign.report.figure_files.make_figures`) draws the jobs, in the
list's order, after the HTML is rendered; the templates lay them out by id. The list's order
is the order of the table of illustrations.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ...signals import BY_NAME
from .. import characteristic_plots, comparison_plots, diagrams
from .. import figures as F
from ..comparison_plots import BodeCurve, Overlay
from ..figures import Axis, Series
from ..style import signal_color

__all__ = ["Axis", "BodeCurve", "FigureJob", "FigureList", "Overlay", "Series", "axis_of",
           "series", "signal_series"]

QUANTITY = {"frequency": "Frequency deviation", "stroke": "Stroke", "power": "Power",
            "head": "Head", "flow": "Flow", "voltage": "Voltage deviation"}
"""The quantity on a figure's axis, by the signal's per-unit base."""
UNIT_TEXT = {"% stroke": "%", "m3/s": "m³/s"}


def axis_of(signal: str, unit, values_pu=None, change: bool = False,
            quantity: str | None = None) -> Axis:
    """The axis of a signal in its engineering unit, for a plan's ``unit`` section: MW for
    the powers (pu of the rated turbine power on the right), Hz or, for deviations below
    0.5 Hz, mHz for the frequency (pu of the rated frequency on the right), % for the
    stroke, m for the head.

    Parameters
    ----------
    signal : str
        Its bench name (:data:`campaign.signals.TABLE`).
    unit : campaign.plan.Unit
        The plan's ``unit`` section (the bases).
    values_pu : array_like, optional
        What the axis will show [pu] (chooses mHz or Hz).
    change : bool
        The axis of the changes from the initial level ("Stroke change [%]").
    quantity : str, optional
        The quantity's words instead of the base's ("Gate stroke").
    """
    sig = BY_NAME[signal]
    words = quantity or QUANTITY.get(sig.base, sig.words)
    if change:
        words = f"{words} change"
    per_pu = sig.per_pu(unit)
    eng = UNIT_TEXT.get(sig.unit, sig.unit)
    pu_label = None
    if sig.base == "frequency":
        hz = per_pu
        big = values_pu is not None and np.size(values_pu) and \
            float(np.nanmax(np.abs(values_pu))) * hz >= 0.5
        per_pu, eng = (hz, "Hz") if big else (1000.0 * hz, "mHz")
        pu_label = f"[pu of {hz:g} Hz]"
    elif sig.base in ("power", "head", "flow"):
        pu_label = f"[pu of {per_pu:g} {eng}]"
    if sig.unit == "pu":
        return Axis(f"{words} [pu]")
    return Axis(f"{words} [{eng}]", per_pu, pu_label)


def signal_series(name: str, label: str, t, y, style="-", width=None) -> Series:
    """A signal's curve in its colour (:data:`campaign.report.style.SIGNAL_COLORS`)."""
    return Series(label, np.asarray(t), np.asarray(y), signal_color(name), style, width, name)


@dataclass
class FigureJob:
    """One figure of the report: made by ``make()``, saved as ``file``, laid out by id."""

    id: str
    caption: str
    make: Callable
    file: str = ""
    size: str = "wide"  # 'wide' (text width) or 'narrow' (characteristics)
    number: int = 0  # its number in the table of illustrations (1, 2...)

    @property
    def src(self) -> str:
        return self.file

    @property
    def stem(self) -> str:
        """The name of its files: ``figure-NN-<id without fig->``."""
        name = self.id[4:] if self.id.startswith("fig-") else self.id
        return f"figure-{self.number:02d}-{name}"

    @property
    def short(self) -> str:
        """The caption without its "Test #N. " prefix, to run in a sentence."""
        text = self.caption.split(". ", 1)[-1] if self.caption.startswith("Test #") else self.caption
        if len(text) > 1 and text[1].islower():
            text = text[0].lower() + text[1:]
        return text


def series(label, t, y, color=None, style="-", width=None) -> Series:
    """One curve of a time plot (``time_s`` [s] and values as arrays)."""
    return Series(label, np.asarray(t), np.asarray(y), color, style, width)


@dataclass
class FigureList:
    """The figures to make, in the order of the table of illustrations.

    Each method adds the figure its drawing function of the same name draws, with that
    function's arguments, and returns the job (the templates refer to it by ``id``).
    """

    jobs: list[FigureJob] = field(default_factory=list)

    def _add(self, fid: str, caption: str, draw: Callable, args, kwargs,
             size: str = "wide") -> FigureJob:
        job = FigureJob(fid, caption, functools.partial(draw, *args, **kwargs), size=size,
                        number=len(self.jobs) + 1)
        self.jobs.append(job)
        return job

    # time plots (Figures 8-23)
    def time_plot(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.figures.time_plot`."""
        return self._add(fid, caption, F.time_plot, args, kwargs)

    def power_with_water_hammer(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.figures.power_with_water_hammer`."""
        return self._add(fid, caption, F.power_with_water_hammer, args, kwargs)

    def stacked_time_plot(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.figures.stacked_time_plot`."""
        return self._add(fid, caption, F.stacked_time_plot, args, kwargs)

    def overlay_plot(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.comparison_plots.overlay_plot`."""
        return self._add(fid, caption, comparison_plots.overlay_plot, args, kwargs)

    def bode(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.comparison_plots.bode`."""
        return self._add(fid, caption, comparison_plots.bode, args, kwargs)

    # characteristics (Figures 2-4 and 7), narrow
    def characteristic(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.characteristic_plots.characteristic`."""
        return self._add(fid, caption, characteristic_plots.characteristic, args, kwargs,
                         size="narrow")

    def servo_characteristic(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.characteristic_plots.servo_characteristic`."""
        return self._add(fid, caption, characteristic_plots.servo_characteristic, args, kwargs,
                         size="narrow")

    # block diagrams (Figures 1, 5 and 6)
    def turbine_diagram(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.diagrams.turbine_diagram`."""
        return self._add(fid, caption, diagrams.turbine_diagram, args, kwargs)

    def governor_diagram(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.diagrams.governor_diagram`."""
        return self._add(fid, caption, diagrams.governor_diagram, args, kwargs)

    def servo_diagram(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.diagrams.servo_diagram`."""
        return self._add(fid, caption, diagrams.servo_diagram, args, kwargs)

    def pss_diagram(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.diagrams.pss_diagram`."""
        return self._add(fid, caption, diagrams.pss_diagram, args, kwargs)
