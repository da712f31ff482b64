"""The report's figure list: the one place where the chapters ask for a figure.

A chapter never draws: it adds a :class:`FigureJob` to the :class:`FigureList` with the
data the figure shows, through the method named after the drawing function of
:mod:`campaign.report.figures` or :mod:`campaign.report.diagrams` that will draw it. The
renderer (:func:`campaign.report.render.make_figures`) draws the jobs, in the list's order,
after the HTML is rendered; the templates lay them out by id. The list's order is the order
of the table of illustrations.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .. import diagrams
from .. import figures as F
from ..figures import BodeCurve, Series

__all__ = ["BodeCurve", "FigureJob", "FigureList", "Series", "series"]


@dataclass
class FigureJob:
    """One figure of the report: made by ``make()``, saved as ``file``, laid out by id."""

    id: str
    caption: str
    make: Callable
    file: str = ""
    size: str = "wide"  # 'wide' (text width) or 'narrow' (characteristics)

    @property
    def src(self) -> str:
        return self.file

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
        job = FigureJob(fid, caption, functools.partial(draw, *args, **kwargs), size=size)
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

    def bode(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.figures.bode`."""
        return self._add(fid, caption, F.bode, args, kwargs)

    # characteristics (Figures 2-4 and 7), narrow
    def characteristic(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.figures.characteristic`."""
        return self._add(fid, caption, F.characteristic, args, kwargs, size="narrow")

    def servo_characteristic(self, fid, caption, *args, **kwargs) -> FigureJob:
        """See :func:`campaign.report.figures.servo_characteristic`."""
        return self._add(fid, caption, F.servo_characteristic, args, kwargs, size="narrow")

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
