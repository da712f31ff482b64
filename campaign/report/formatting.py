"""How numbers appear in the reports and the terminal: one function for every table, so that a
test can format ``results.json`` the same way and find the numbers in the PDF.

A number is shown with a few significant digits relative to the scale of the quantity it
belongs to (a frequency deviation's level beside its dip, a power beside its rated value):
what is float noise at that scale (``-4.311e-16`` beside ``0.05``) reads ``0``, and nothing
reads ``-0.0000``.
"""

from __future__ import annotations

import math

DASH = "–"
"""Shown for a value that was not computed."""

NOISE_ABS = 1e-12
"""Below this magnitude a number is float noise whatever its unit (pu, s, Hz, %, deg...)."""

NOISE_REL = 1e-9
"""A number smaller than this share of its quantity's scale is float noise."""


def is_noise(x: float, scale: float | None = None) -> bool:
    """Whether ``x`` is float noise: below :data:`NOISE_ABS`, or below :data:`NOISE_REL` of
    ``scale``."""
    s = abs(scale) if scale is not None and math.isfinite(scale) else 0.0
    return abs(x) < max(NOISE_ABS, NOISE_REL * s)


def _zero_free(text: str) -> str:
    """``-0.000`` and ``+0.0`` read ``0`` (a rounded zero has no sign and no decimals)."""
    try:
        return "0" if float(text) == 0.0 else text
    except ValueError:
        return text


def fmt_value(x, digits: int = 4, scale: float | None = None) -> str:
    """A number with ``digits`` significant digits, or a dash if absent.

    Parameters
    ----------
    x : float, int, bool, str or None
        The value. Booleans read "yes"/"no"; strings pass through; None and NaN read a dash.
    digits : int
        Significant digits: of the number itself (``-0.02892``), or of ``scale`` when given.
    scale : float, optional
        The magnitude of the quantity ``x`` belongs to (a signal's largest level or change in
        a table's row): the number gets the decimals that give ``scale`` ``digits``
        significant digits (``fmt_value(-0.0029913, scale=0.0206)`` is ``-0.00299``), and what
        is float noise at that scale reads ``0`` (``fmt_value(1e-16, scale=0.05)``).
    """
    if x is None:
        return DASH
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if not math.isfinite(x):
            return DASH
        if is_noise(x, scale):
            return "0"
        if scale is not None and math.isfinite(scale) and scale > 0:
            decimals = max(0, digits - 1 - math.floor(math.log10(abs(scale))))
            return _zero_free(f"{x:.{decimals}f}")
        return _zero_free(f"{x:.{digits}g}")
    return str(x)


def row_scale(*values) -> float | None:
    """The scale of a table row's values: the largest magnitude among them (None if none is
    a finite number)."""
    finite = [abs(v) for v in values if isinstance(v, float | int) and not isinstance(v, bool)
              and math.isfinite(v)]
    return max(finite) if finite and max(finite) > 0 else None


def fmt_fixed(x, decimals: int = 1) -> str:
    """A number with a fixed number of decimals (``75.0``), or a dash if absent; a value that
    rounds to zero reads ``0.0``, never ``-0.0``."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return DASH
    text = f"{x:.{decimals}f}"
    return text.lstrip("-+") if float(text) == 0.0 else text


BOOLEAN_METRICS = {"stable"}
"""Metrics whose value is yes (1) or no (0)."""


def fmt_actual(metric: str | None, x) -> str:
    """A judged metric's value: "yes"/"no" for a yes-or-no metric, else :func:`fmt_value`."""
    if metric in BOOLEAN_METRICS and x is not None:
        return "yes" if x >= 0.5 else "no"
    return fmt_value(x)


def fmt_expected(e) -> str:
    """The check of an anticipated result: ``0.1 ± 0.005``, ``0.5 … 2.5``, ``≤ 0``, ``yes``.

    ``e`` has the fields ``expected``, ``tolerance``, ``min`` and ``max`` (and ``metric``):
    the plan's :class:`~campaign.plan.schema.Expectation`, or its
    :class:`~campaign.analysis.records.Judgement`.
    """
    if getattr(e, "metric", None) in BOOLEAN_METRICS:
        lo = e.min if e.min is not None else e.expected
        if lo is not None:
            return "yes" if lo >= 0.5 else "no"
    if e.expected is not None:
        return f"{fmt_value(e.expected)} ± {fmt_value(e.tolerance)}"
    lo, hi = e.min, e.max
    if lo is not None and hi is not None:
        return f"{fmt_value(lo)} … {fmt_value(hi)}"
    if lo is not None:
        return f"≥ {fmt_value(lo)}"
    if hi is not None:
        return f"≤ {fmt_value(hi)}"
    return DASH
