"""Read a plan file into a :class:`~campaign.plan.schema.Plan`, with one-line errors.

Every error is one line, ``file:line: key.path: what was wrong; what is expected``. A
validator of :mod:`~campaign.plan.schema` may start its message with a key path relative to
its model (``characteristics.table.stroke_mm: ...``): the error is then located at that key.

Before anything is built, the file's size is bounded (:data:`MAX_PLAN_BYTES`, checked before
it is read), and the parser's events bound the values the plan expands to
(:data:`MAX_VALUES`, aliases counted each time they are used, so that a YAML alias bomb is
refused before it is expanded) and its depth (:data:`MAX_DEPTH`).

:mod:`.load` holds the entry points (:func:`load_plan`, :func:`parse_plan`), :mod:`.document`
the YAML document's parsing and lines, :mod:`.messages` the one-line messages of the
validation errors. Every name is importable from here.
"""

from __future__ import annotations

from .document import MAX_DEPTH, MAX_VALUES
from .load import MAX_PLAN_BYTES, load_plan, parse_plan, plan_checksum

__all__ = ["load_plan", "parse_plan", "plan_checksum", "MAX_PLAN_BYTES", "MAX_VALUES", "MAX_DEPTH"]
