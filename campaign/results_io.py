"""The analysis' and the validation's results as JSON: the one place where a result record is
written (``results.json``, ``validation.json``, the commands' ``--json``) and read back.

A record is a pydantic model, a :class:`Record`: the analysis' are in
:mod:`campaign.analysis.records`, the validation's in :mod:`campaign.validation.records`.
What the JSON holds, and what a record holds in memory:

* a key is written only when it was set: a figure that a test's kind or its signals do not
  give is absent from the file, and is None in the record;
* a number that is not finite (a figure that could not be computed: NaN) is ``null`` in the
  file and None in the record, whether the record was just computed or read back;
* numpy scalars and arrays are plain numbers and lists;
* the analysis' results (a record whose class sets ``round_on_write``: ``results.json``, a
  run's ``--json``) have their numbers written with :data:`SIGNIFICANT_DIGITS` significant
  digits, and float noise (below :data:`NOISE_ABS`) as 0: ``75.0``, not
  ``74.99999999999994`` (in memory a record keeps every digit; the traces' CSV files are
  not written here and keep theirs; the validation's records, whose fitted values a
  written plan repeats, keep every digit);
* a key that an earlier version of campaign wrote under another name is read under that
  name too (the field's ``validation_alias``); a key no record knows is ignored.

:func:`to_json` and :func:`from_json` are the pair every writer and reader goes through;
:func:`dumps` is the text of a file. Reading a file safely (its size, its encoding, the one
line that names it) is the run folder's (:func:`campaign.run_folder.read_json`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import ClassVar, TypeVar

import numpy as np
from pydantic import BaseModel, ConfigDict, ValidationError, field_validator


class RecordError(ValueError):
    """A JSON object is not the record campaign writes (the key and what is wrong)."""


def plain(value):
    """A value as JSON holds it: numpy scalars and arrays as numbers and lists, a number that
    is not finite as None, tuples as lists; dicts and lists element by element (any other
    object, a dataclass of the analysis, as it is)."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    return value


SIGNIFICANT_DIGITS = 9
"""Significant digits of a number in a results file: far beyond any measurement's, and
short of the last digits of binary floating point."""

NOISE_ABS = 1e-12
"""A number below this magnitude is float noise in any of the results' units (pu, s, Hz,
%, deg): written as 0 (:data:`campaign.report.formatting.NOISE_ABS` shows it so)."""


def rounded(value):
    """A JSON value with its numbers to :data:`SIGNIFICANT_DIGITS` significant digits and
    float noise as 0, dicts and lists element by element (booleans, integers, strings and
    None as they are)."""
    if isinstance(value, float):
        if not math.isfinite(value):
            return value
        if abs(value) < NOISE_ABS:
            return 0.0
        return float(f"{value:.{SIGNIFICANT_DIGITS}g}")
    if isinstance(value, dict):
        return {k: rounded(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [rounded(v) for v in value]
    return value


class Record(BaseModel):
    """A result record: built from keyword arguments, a JSON object or a dataclass of the
    analysis with the same field names (``StepRecord.model_validate(step_figures)``); every
    value is made :func:`plain` first, so that a figure not computed is None."""

    model_config = ConfigDict(extra="ignore", from_attributes=True, frozen=True)

    round_on_write: ClassVar[bool] = False
    """Whether :func:`to_json` writes the record's numbers :func:`rounded`."""

    @field_validator("*", mode="before")
    @classmethod
    def _plain(cls, value):
        return plain(value)


R = TypeVar("R", bound=Record)


def to_json(record: Record) -> dict:
    """The JSON object of a record: the keys that were set, ``null`` for what was not
    computed, the numbers :func:`rounded` if the record's class says so
    (``round_on_write``)."""
    data = record.model_dump(mode="json", exclude_unset=True)
    return rounded(data) if record.round_on_write else data


def from_json(cls: type[R], data) -> R:
    """A record of type ``cls`` from its JSON object (a record of that type is returned as
    it is).

    Raises
    ------
    RecordError
        The object is not one: the first bad key's path and what is wrong with it.
    """
    try:
        return cls.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        first = errors[0]
        where = ".".join(str(k) for k in first["loc"]) or cls.__name__
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        raise RecordError(f"{where}: {first['msg']}{more}") from None


def dumps(data: Record | dict) -> str:
    """The text of a results file: a record's (or a JSON object's) JSON, indented."""
    if isinstance(data, Record):
        data = to_json(data)
    return json.dumps(data, indent=1) + "\n"


def write_json(path: Path, data: Record | dict) -> None:
    """Write a record (or its JSON object) to ``path`` as :func:`dumps` gives it."""
    Path(path).write_text(dumps(data))
