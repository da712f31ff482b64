"""How numbers appear in the reports: one function for every table, so that a test can
format ``results.json`` the same way and find the numbers in the PDF."""

from __future__ import annotations

import math

DASH = "–"
"""Shown for a value that was not computed."""


def fmt_value(x, digits: int = 4) -> str:
    """A number with ``digits`` significant digits (``-0.02892``), or a dash if absent.

    Booleans read "yes"/"no"; strings pass through.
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
        return f"{x:.{digits}g}"
    return str(x)


def fmt_fixed(x, decimals: int = 1) -> str:
    """A number with a fixed number of decimals (``75.0``), or a dash if absent."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return DASH
    return f"{x:.{decimals}f}"


def fmt_expected(e) -> str:
    """The check of an anticipated result: ``0.1 ± 0.005``, ``0.5 … 2.5``, ``≤ 0``.

    ``e`` has the fields ``expected``, ``tolerance``, ``min`` and ``max``: the plan's
    :class:`~campaign.plan.schema.Expectation`, or its
    :class:`~campaign.analysis.records.Judgement`.
    """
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
