"""The entry points: a plan file read (bounded, UTF-8) and its text parsed and validated."""

from __future__ import annotations

import codecs
import hashlib
import os
from pathlib import Path

import yaml
from pydantic import ValidationError

from ...errors import PlanError
from ..schema import Plan
from .document import (
    _REPARSE_CHARS,
    MAX_DEPTH,
    _BadScalar,
    _BadShape,
    _FastLoader,
    _line_map,
    _parse,
    _PythonLoader,
)
from .messages import _clean_loc, _describe, _format_loc, _shape

_REQUIRED_SECTIONS = "campaign, unit, governor, servo and tests"
MAX_PLAN_BYTES = 4_000_000
"""Largest plan file [bytes]; the example is 12 kB, a large real plan some 100 kB."""


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def parse_plan(text: str, source: str = "<plan>") -> Plan:
    """Parse and validate the YAML text of a plan.

    Raises
    ------
    PlanError
        With one line: ``source:line: key.path: what was wrong; what is expected``.
    """
    if len(text) > MAX_PLAN_BYTES:
        raise PlanError(
            f"{source}: the plan is {len(text):,} characters long, more than the "
            f"{MAX_PLAN_BYTES:,} a plan may have; expected a plan's YAML text"
        )
    shape_checked: list = []
    try:
        try:
            node, data = _parse(text, _FastLoader, shape_checked)
        except yaml.YAMLError as fast:  # parse again with the Python parser: its messages say more
            if len(text) > _REPARSE_CHARS or "nesting depth" in str(fast):
                raise
            try:
                node, data = _parse(text, _PythonLoader, shape_checked)
            except RecursionError:  # the Python composer recurses; libyaml's message then
                raise fast from None
    except _BadShape as bad:
        line, path, what = bad.args
        raise PlanError(f"{source}:{line}: {_format_loc(path)}: {what}") from None
    except _BadScalar as bad:
        path, scalar, exc = bad.args
        tag = scalar.tag.rsplit(":", 1)[-1]
        kind = {"timestamp": "a date", "int": "an integer", "float": "a number"}.get(tag, tag)
        hint = " (YYYY-MM-DD)" if tag == "timestamp" else ""
        raise PlanError(_one_line(
            f"{source}:{scalar.start_mark.line + 1}: {_format_loc(path)}: got "
            f"{scalar.value!r}, which YAML cannot read as {kind} ({exc}); expected {kind}{hint}"
        )) from None
    except yaml.reader.ReaderError as exc:  # a character YAML refuses (NUL, control)
        char = chr(exc.character) if isinstance(exc.character, int) else str(exc.character)
        at = max(text.find(char), 0)
        line = text.count("\n", 0, at) + 1
        column = at - (text.rfind("\n", 0, at) + 1) + 1
        raise PlanError(
            f"{source}:{line}: YAML syntax error: the character U+{ord(char[:1] or ' '):04X} "
            f"at column {column} is not allowed in YAML ({exc.reason}); expected printable "
            "text (a binary file?)"
        ) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f":{mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        detail = [f"column {mark.column + 1}"] if mark is not None else []
        context, cmark = getattr(exc, "context", None), getattr(exc, "context_mark", None)
        if context:
            detail.append(context + (f" (from line {cmark.line + 1})" if cmark is not None else ""))
        if "'\\t'" in problem:
            detail.append("indent with spaces, not tabs")
        if "nesting depth" in problem:
            detail.append(f"expected a plan's few levels of keys and lists, at most {MAX_DEPTH}")
        more = f" ({'; '.join(detail)})" if detail else ""
        raise PlanError(_one_line(f"{source}{where}: YAML syntax error: {problem}{more}")) from None
    expected = f"expected a plan: a YAML mapping with the keys {_REQUIRED_SECTIONS}"
    if node is None:
        raise PlanError(f"{source}:1: (top level): the file is empty; {expected}")
    if not isinstance(data, dict):
        raise PlanError(
            f"{source}:{node.start_mark.line + 1}: (top level): the file is {_shape(data)}; "
            f"{expected}"
        )
    problems: list = []
    lines = _line_map(node, problems=problems)
    if problems:
        path, line, what = problems[0]
        raise PlanError(f"{source}:{line}: {_format_loc(path)}: {what}")
    try:
        return Plan.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        err = errors[0]
        raw_loc = tuple(err["loc"])
        what, extra = _describe(err, raw_loc)
        loc = _clean_loc(raw_loc) + extra
        line = None
        for n in range(len(loc), -1, -1):
            if loc[:n] in lines:
                line = lines[loc[:n]]
                break
        where = f":{line}" if line is not None else ""
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        raise PlanError(_one_line(f"{source}{where}: {_format_loc(loc)}: {what}{more}")) from None


def load_plan(path: str | Path) -> Plan:
    """Read and validate a plan file.

    Parameters
    ----------
    path : str or Path
        The plan's YAML file: UTF-8 text of at most :data:`MAX_PLAN_BYTES` bytes.

    Returns
    -------
    Plan
        The validated plan; relative file names in it are relative to the file's folder.

    Raises
    ------
    PlanError
        One line naming the file, the line, the key and what is expected.
    """
    path = Path(path)
    return parse_plan(_read_text(path), source=str(path))


def _read_text(path: Path) -> str:
    """A plan file's text: refused before it is read if too large, and if not UTF-8 text."""
    too_big = (f"more than the {MAX_PLAN_BYTES:,} bytes a plan may have; expected a plan's "
               "YAML text (a plan is some tens of kB)")
    try:
        with path.open("rb") as f:
            size = os.fstat(f.fileno()).st_size
            if size > MAX_PLAN_BYTES:
                raise PlanError(f"{path}: the file is {size:,} bytes, {too_big}")
            data = f.read(MAX_PLAN_BYTES + 1)  # a device or a pipe says no size
    except FileNotFoundError:
        raise PlanError(f"{path}: no such plan file; expected the path of a plan's YAML file") from None
    except IsADirectoryError:
        raise PlanError(f"{path}: is a folder; expected the path of a plan's YAML file") from None
    except OSError as exc:
        raise PlanError(_one_line(f"{path}: cannot read the plan ({exc.strerror or exc})")) from None
    if len(data) > MAX_PLAN_BYTES:
        raise PlanError(f"{path}: the file holds {too_big}")
    if data.startswith((codecs.BOM_UTF32_LE, codecs.BOM_UTF32_BE, codecs.BOM_UTF16_LE,
                        codecs.BOM_UTF16_BE)):
        raise PlanError(f"{path}:1: cannot read the plan: it is UTF-16 or UTF-32 text (its "
                        "byte order mark says so); expected a UTF-8 text file")
    nul = data.find(b"\0")
    if nul >= 0:
        line = data.count(b"\n", 0, nul) + 1
        raise PlanError(
            f"{path}:{line}: cannot read the plan: byte {nul} is NUL, "
            "so it is a binary file; expected a UTF-8 text file"
        )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise PlanError(
            f"{path}:{line}: cannot read the plan: byte "
            f"{exc.start} is not UTF-8; expected a UTF-8 text file"
        ) from None


def plan_checksum(path: str | Path) -> str:
    """SHA-256 of a plan file's bytes."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
