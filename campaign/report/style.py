"""The house style of every figure of the reports: one rcParams context, one colour cycle.

Figures are :class:`matplotlib.figure.Figure` objects made without pyplot (no screen, no
global state), saved as SVG with their text kept as text, and laid out by the templates at
the text width.
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no screen, whatever the environment says

from cycler import cycler  # noqa: E402  (after the backend)
from matplotlib.figure import Figure  # noqa: E402

TEXT_WIDTH_IN = 6.3
"""Width of a figure [in]: the A4 text width between the report's margins (16 cm)."""

COLORS = {
    "test": "#0b4f8a",       # the test, or the signal the figure is about
    "second": "#d9730d",     # the second signal of a pair (gate beside the PID output)
    "model": "#2b9348",      # simulation with the plan's model
    "classical": "#9d4edd",  # simulation with the classical model
    "load": "#6c757d",       # the island's load, references
    "mark": "#c1121f",       # water hammer, resonance, limits
    "grey": "#b8b8b8",       # points the analysis does not trust (low coherence)
}

HOUSE_STYLE = {
    "font.family": "DejaVu Sans",
    "font.size": 8.0,
    "axes.titlesize": 8.0,
    "axes.labelsize": 8.0,
    "legend.fontsize": 7.0,
    "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0,
    "lines.linewidth": 1.0,
    "lines.markersize": 3.5,
    "axes.linewidth": 0.6,
    "axes.grid": True,
    "grid.linewidth": 0.4,
    "grid.color": "#d0d0d0",
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.prop_cycle": cycler(color=[COLORS[k] for k in
                                     ("test", "second", "model", "classical", "load", "mark")]),
    "axes.formatter.useoffset": False,
    "axes.formatter.limits": (-4, 5),
    "legend.frameon": False,
    "legend.handlelength": 1.8,
    "figure.dpi": 100,
    "figure.constrained_layout.use": False,  # fixed margins: twice as fast to draw
    "figure.subplot.wspace": 0.32,
    "figure.subplot.hspace": 0.12,
    "svg.fonttype": "none",  # text stays text: small files, searchable PDF
    "svg.hashsalt": "campaign-report",  # reproducible element ids
    "path.simplify": True,
    "path.simplify_threshold": 0.5,
}
"""The rcParams of every figure."""


@contextmanager
def house_style():
    """Apply :data:`HOUSE_STYLE` (to make and to save a figure)."""
    with matplotlib.rc_context(HOUSE_STYLE):
        yield


MARGINS_IN = {"left": 0.68, "right": 0.12, "bottom": 0.42, "top": 0.14}
"""Fixed margins of the axes [in]: room for the tick labels and the axis labels."""


def new_figure(height_in: float = 2.6, width_in: float = TEXT_WIDTH_IN, **margins_in) -> Figure:
    """An empty figure in the house style with fixed margins (call inside :func:`house_style`).

    ``margins_in`` overrides :data:`MARGINS_IN` (``top=0.3`` for a panel title...).
    """
    m = {**MARGINS_IN, **margins_in}
    fig = Figure(figsize=(width_in, height_in))
    fig.subplots_adjust(left=m["left"] / width_in, right=1 - m["right"] / width_in,
                        bottom=m["bottom"] / height_in, top=1 - m["top"] / height_in)
    return fig


def save_svg(figure: Figure, path: str | Path) -> Path:
    """Write a figure as SVG (vector, text as text, no date in the file)."""
    path = Path(path)
    with house_style():
        figure.savefig(path, format="svg", metadata={"Date": None})
    return path
