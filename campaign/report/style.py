"""The house style of every figure of the reports: one rcParams context, one palette.

Figures are :class:`matplotlib.figure.Figure` objects made without pyplot (no screen, no
global state), saved as SVG with their text kept as text (laid out by the templates at the
text width), as PNG, and as the CSV of the curves they plot (:func:`save_figure`).

Colours: each signal has one colour in every figure (:data:`SIGNAL_COLORS`), and each
model its own (:data:`MODEL_COLORS`), which no signal uses: a model's curve beside a
record is told from it by colour and dash alike.
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

import matplotlib
import numpy as np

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

SIGNAL_COLORS = {
    "freq_dev": "#1f5fa8",   # blue
    "pid_out": "#e07b00",    # orange
    "gate": "#2a9d3f",       # green
    "TU_pelec": "#c0262d",   # red
    "TU_pmec": "#e377c2",    # pink
    "Sim_pmec": "#7b4fb0",   # purple
    "Sim_pelec": "#5f6b75",  # slate (the island's load)
    "pmec": "#8c564b",       # brown
    "head": "#138d90",       # teal
    "flow": "#4d6d9a",       # steel blue
    "pss_dv": "#b8860b",     # dark gold
}
"""One colour per signal, in every figure of the report (by the bench names of
:mod:`campaign.signals`)."""

MODEL_COLORS = {
    "plan": "#111111",       # the plan's model: black, dashed
    "extended": "#d1007a",   # the extended model: magenta, dash-dot
    "classical": "#8a8a8a",  # the classical model: grey, dotted
    "validated": "#111111",  # the validated model (Exported model chapter): black, dashed
    "standard": "#0096c7",   # the exported standard model: cyan, dash-dot
}
"""One colour per model; no signal uses them."""

MODEL_DASHES = {"plan": "--", "extended": "-.", "classical": ":", "validated": "--",
                "standard": "-."}
"""One dash per model."""

RAW_ALPHA = 0.3
"""How much of its colour a raw record drawn light behind its filtered trace keeps (mixed
with white: an opaque light colour, cheaper in the PDF than transparency)."""


def light(color: str, share: float = RAW_ALPHA) -> str:
    """``color`` mixed with white, ``share`` of the colour kept (``'#rrggbb'``)."""
    from matplotlib.colors import to_rgb

    r, g, b = (1 - share + share * c for c in to_rgb(color))
    return f"#{round(255 * r):02x}{round(255 * g):02x}{round(255 * b):02x}"


def signal_color(name: str) -> str:
    """The colour of a signal (its bench name); grey for a name the table does not know."""
    return SIGNAL_COLORS.get(name, COLORS["load"])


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
    "legend.frameon": True,
    "legend.framealpha": 1.0,
    "legend.facecolor": "white",
    "legend.edgecolor": "#cccccc",
    "legend.fancybox": False,
    "legend.borderaxespad": 0.0,
    "legend.columnspacing": 1.4,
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
    """Write a figure as SVG (vector, text as text, no date in the file), its groups that
    carry nothing but an id flattened (:func:`flatten_svg`)."""
    import io

    path = Path(path)
    buf = io.BytesIO()
    with house_style():
        figure.savefig(buf, format="svg", metadata={"Date": None})
    path.write_bytes(flatten_svg(buf.getvalue()))
    return path


def flatten_svg(data: bytes) -> bytes:
    """An SVG with its ``<g>`` elements that carry only an id (matplotlib wraps every
    artist, tick and label in one) replaced by their children, and without its metadata:
    the same drawing in less than half the elements, which the PDF's layout reads faster."""
    import xml.etree.ElementTree as ET

    svg = "http://www.w3.org/2000/svg"
    ET.register_namespace("", svg)
    ET.register_namespace("xlink", "http://www.w3.org/1999/xlink")
    g, meta = f"{{{svg}}}g", f"{{{svg}}}metadata"

    def flatten(el):
        for child in el:
            flatten(child)
        kept = []
        for child in el:
            if child.tag == g and set(child.attrib) <= {"id"}:
                kept.extend(child)
            elif child.tag != meta:
                kept.append(child)
        el[:] = kept

    root = ET.fromstring(data)
    flatten(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True)


PNG_DPI = 150
"""Resolution of the PNG copies [dots per inch]: a 16 cm wide figure is 945 pixels."""


def save_png(figure: Figure, path: str | Path) -> Path:
    """Write a figure as PNG at :data:`PNG_DPI`, on white (to paste in a document)."""
    path = Path(path)
    with house_style():
        figure.savefig(path, format="png", dpi=PNG_DPI, facecolor="white",
                       metadata={"Software": None})
    return path


# ------------------------------------------------------------------- the curves drawn

def record_curve(figure: Figure, x, y, x_label: str, y_label: str) -> None:
    """Remember a curve drawn on ``figure`` for its CSV (:func:`write_curves_csv`).

    ``x_label`` and ``y_label`` name the columns with their units (``"Time [s]"``,
    ``"Test, gate stroke [%]"``); curves that share the same abscissa array share its column.
    """
    curves = figure.__dict__.setdefault("campaign_curves", [])
    curves.append((x_label, y_label, x, y))


MAX_POINTS = 800
"""Most points drawn per curve (min-max envelope beyond, every peak kept): five per
millimetre of a figure, finer than the line's width."""

def thin_indices(values, max_points: int | None = None) -> np.ndarray:
    """The samples a thinned curve keeps: the min and max of each of ``max_points / 2``
    buckets (all of them for a curve shorter than ``max_points``), in order."""
    max_points = max_points or MAX_POINTS
    y = np.asarray(values, dtype=float)
    n = y.size
    if n <= max_points:
        return np.arange(n)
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
    return np.unique(np.minimum(idx, n - 1))


def curves_table(figure: Figure) -> tuple[list[str], list[list]]:
    """The CSV of a figure as (header, columns): each abscissa once, followed by the curves
    drawn on it, in the order drawn, at the samples any of them kept when thinned for
    drawing (every extreme of every curve); a diagram's texts when it has no curves."""
    import numpy as np

    curves = figure.__dict__.get("campaign_curves") or []
    if not curves:  # a block diagram: its texts
        texts = [t.get_text() for ax in figure.axes for t in ax.texts]
        return ["Text of the diagram"], [[" ".join(t.split()) for t in texts if t.strip()]]
    groups: list[tuple[str, object, list]] = []  # (x label, x, [(y label, y)])
    for x_label, y_label, x, y in curves:
        for g in groups:
            if g[0] == x_label and (g[1] is x or (np.shape(g[1]) == np.shape(x)
                                                 and np.array_equal(g[1], x))):
                g[2].append((y_label, y))
                break
        else:
            groups.append((x_label, x, [(y_label, y)]))
    header, columns, seen = [], [], {}
    for x_label, x, ys in groups:
        x = np.asarray(x, dtype=float)
        keep = np.unique(np.concatenate(
            [thin_indices(np.nan_to_num(np.asarray(y, dtype=float))) for _, y in ys]))
        for label, values in [(x_label, x), *ys]:
            k = seen.get(label, 0)
            seen[label] = k + 1
            header.append(label if k == 0 else f"{label} ({k + 1})")
            columns.append(np.asarray(values, dtype=float)[keep])
    return header, columns


def write_curves_csv(figure: Figure, path: str | Path) -> Path:
    """Write the curves a figure plots as CSV: one column per abscissa and per curve, with
    their units in the header; shorter columns end blank. Numbers with 7 significant
    figures (no float noise)."""
    import csv

    import numpy as np

    path = Path(path)
    header, columns = curves_table(figure)
    rows = max((len(c) for c in columns), default=0)
    text_cols = []
    for c in columns:
        if len(c) and isinstance(c[0], str):
            text_cols.append(list(c) + [""] * (rows - len(c)))
        else:
            finite = np.abs(c[np.isfinite(c)])
            tiny = 1e-9 * float(finite.max()) if finite.size else 0.0
            cells = [_number(v, tiny) for v in c]
            text_cols.append(cells + [""] * (rows - len(cells)))
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(zip(*text_cols, strict=True))
    return path


def _number(v: float, tiny: float = 0.0) -> str:
    """A CSV number: 7 significant figures, blank for NaN, 0 below ``tiny`` (a billionth of
    its column's largest: float noise, ``1e-15`` of a curve in MW)."""
    if v != v:
        return ""
    if abs(v) <= tiny:
        return "0"
    text = f"{v:.7g}"
    return "0" if text in ("-0", "0") else text


def save_figure(figure: Figure, svg_path: str | Path) -> list[Path]:
    """Write a figure as SVG at ``svg_path``, and beside it as PNG and as the CSV of its
    curves (same name, ``.png`` and ``.csv``); returns the three paths."""
    svg_path = Path(svg_path)
    return [save_svg(figure, svg_path), save_png(figure, svg_path.with_suffix(".png")),
            write_curves_csv(figure, svg_path.with_suffix(".csv"))]
