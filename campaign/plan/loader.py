"""Read a plan file into a :class:`~campaign.plan.schema.Plan`, with one-line errors.

Every error is one line, ``file:line: key.path: what was wrong; what is expected``. A
validator of :mod:`~campaign.plan.schema` may start its message with a key path relative to
its model (``characteristics.table.stroke_mm: ...``): the error is then located at that key.

Before anything is built, the file's size is bounded (:data:`MAX_PLAN_BYTES`, checked before
it is read), and the parser's events bound the values the plan expands to
(:data:`MAX_VALUES`, aliases counted each time they are used, so that a YAML alias bomb is
refused before it is expanded) and its depth (:data:`MAX_DEPTH`).
"""

from __future__ import annotations

import codecs
import datetime as _dt
import difflib
import hashlib
import os
import re
import types
import typing
from dataclasses import dataclass
from pathlib import Path

import yaml
from pydantic import BaseModel, ValidationError

from ..errors import PlanError
from .schema import Plan

_REQUIRED_SECTIONS = "campaign, unit, governor, servo and tests"
_KEY_PATH = re.compile(r"^([A-Za-z_]\w*(?:\.[A-Za-z_]\w*|\[\d+\])*): (.+)$")
_PATH_PART = re.compile(r"\.?([A-Za-z_]\w*)|\[(\d+)\]")
_BOUND_TYPES = {"greater_than", "greater_than_equal", "less_than", "less_than_equal"}


class _PythonLoader(yaml.SafeLoader):
    """PyYAML's safe loader, reading ``1e-3`` and ``2E5`` as numbers (see below)."""


class _FastLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # libyaml when installed
    """The same on libyaml's parser."""


# YAML 1.1 (PyYAML) reads 1e-3 or 1.0e5 as texts: its numbers need a dot and a signed
# exponent. Engineers write them as numbers (YAML 1.2 does too); a quoted '1e-3' stays a text.
_EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")
for _loader in (_PythonLoader, _FastLoader):
    _loader.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT_FLOAT,
                                  list("-+.0123456789"))

MAX_PLAN_BYTES = 4_000_000
"""Largest plan file [bytes]; the example is 12 kB, a large real plan some 100 kB."""
MAX_VALUES = 100_000
"""Most keys, values and list items a plan may expand to (the example has about 1,000)."""
MAX_DEPTH = 32
"""Deepest nesting of mappings and lists (the example's is 6)."""
_REPARSE_CHARS = 1_000_000  # the Python parser re-reads a broken plan up to this size


class _BadScalar(Exception):
    """A scalar YAML resolves to a type but cannot build (``2027-13-45``, ``!!int abc``)."""


class _BadShape(Exception):
    """The plan expands to too many values or nests too deep: ``(line, path, what)``."""


@dataclass
class _Open:
    """A mapping or list the event scan is inside, to name the key paths."""

    path: tuple
    mapping: bool
    index: int = 0
    key: object = None
    awaiting_key: bool = True


def _child_path(stack: list[_Open], event) -> tuple:
    if not stack:
        return ()
    parent = stack[-1]
    if not parent.mapping:
        return parent.path + (parent.index,)
    if parent.awaiting_key:  # the key itself
        value = getattr(event, "value", None)
        return parent.path + ((value,) if isinstance(value, str) else ())
    return parent.path + (parent.key,)


def _child_done(stack: list[_Open], event) -> None:
    if not stack:
        return
    parent = stack[-1]
    if not parent.mapping:
        parent.index += 1
    elif parent.awaiting_key:
        value = getattr(event, "value", None)
        parent.key = value if isinstance(value, str) else "?"
        parent.awaiting_key = False
    else:
        parent.awaiting_key = True


def _check_shape(text: str, loader_class) -> None:
    """Bound the values a plan expands to and its depth, from its parse events.

    Composing a document builds every node, and constructing it expands every alias: that is
    what a YAML alias bomb ("billion laughs"), a huge file or a deep nest exhausts. The
    events give the figures without building anything: a scalar is one value, a mapping or a
    list one plus its contents, and an alias counts the values of its anchor each time it is
    used.

    Raises ``_BadShape(line, path, what)``, or ``yaml.YAMLError`` for a syntax error.
    """
    scalar, alias = yaml.ScalarEvent, yaml.AliasEvent
    opens = (yaml.MappingStartEvent, yaml.SequenceStartEvent)
    closes = (yaml.MappingEndEvent, yaml.SequenceEndEvent)
    loader = loader_class(text)
    try:
        stack: list[tuple[int, str | None]] = []  # open collections: (count at start, anchor)
        sizes: dict[str, int] = {}
        count = n_events = 0
        aliases = False
        while True:
            event = loader.get_event()
            n_events += 1
            kind = type(event)
            if kind is scalar:
                count += 1
                if event.anchor is not None:
                    sizes[event.anchor] = 1
            elif kind in opens:
                count += 1
                stack.append((count - 1, event.anchor))
                if len(stack) > MAX_DEPTH:
                    raise _BadShape(*_locate(text, loader_class, n_events), (
                        f"the plan nests more than {MAX_DEPTH} mappings and lists deep here; "
                        "expected a plan's few levels of keys and lists"))
            elif kind in closes:
                start, anchor = stack.pop()
                if anchor is not None:
                    sizes[anchor] = count - start
            elif kind is alias:
                count += sizes.get(event.anchor, 1)  # 1: undefined or recursive (told later)
                aliases = True
            elif event is None or kind is yaml.StreamEndEvent:
                return
            if count > MAX_VALUES:
                what = (f"the aliases expand the plan to more than {MAX_VALUES:,} values"
                        if aliases else f"the plan holds more than {MAX_VALUES:,} values")
                raise _BadShape(*_locate(text, loader_class, n_events), (
                    f"{what}; expected at most {MAX_VALUES:,} keys, values and list items in "
                    "all (aliases count each time they are used)"))
    finally:
        loader.dispose()


def _locate(text: str, loader_class, n_events: int) -> tuple[int, tuple]:
    """The line and the key path of a document's ``n_events``-th parse event."""
    loader = loader_class(text)
    try:
        stack: list[_Open] = []
        for _ in range(n_events - 1):
            event = loader.get_event()
            if isinstance(event, yaml.CollectionEndEvent):
                stack.pop()
                _child_done(stack, event)
            elif isinstance(event, yaml.CollectionStartEvent):
                stack.append(_Open(_child_path(stack, event),
                                   isinstance(event, yaml.MappingStartEvent)))
            elif isinstance(event, yaml.NodeEvent):
                _child_done(stack, event)
        event = loader.get_event()
        return event.start_mark.line + 1, _child_path(stack, event)
    finally:
        loader.dispose()


def _parse(text: str, loader_class, shape_checked: list):
    """One parse: the node tree (for the lines) and the data built from it.

    Raises ``yaml.YAMLError`` for a syntax error, ``_BadShape`` for a plan too large or too
    deep, and ``_BadScalar(path, node, exc)`` for a scalar that cannot be built. The shape is
    checked once: ``shape_checked`` holds True once a parser's scan went through.
    """
    if not shape_checked:
        _check_shape(text, loader_class)
        shape_checked.append(True)
    loader = loader_class(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None, None
        try:
            return node, loader.construct_document(node)
        except (ValueError, TypeError, OverflowError) as exc:
            raise _BadScalar(*_bad_scalar(node), exc) from None
    finally:
        loader.dispose()


def _bad_scalar(node, path=(), ancestors=()):
    """The first scalar of a node tree that cannot be built: (key path, node)."""
    if id(node) in ancestors:
        return None
    ancestors = ancestors + (id(node),)
    if isinstance(node, yaml.ScalarNode):
        try:
            yaml.constructor.SafeConstructor().construct_object(node, deep=True)
        except (ValueError, TypeError, OverflowError, yaml.YAMLError):
            return path, node
        return None
    children = []
    if isinstance(node, yaml.MappingNode):
        children = [(path + (k.value,), v) for k, v in node.value]
    elif isinstance(node, yaml.SequenceNode):
        children = [(path + (i,), v) for i, v in enumerate(node.value)]
    for sub, child in children:
        found = _bad_scalar(child, sub, ancestors)
        if found is not None:
            return found
    return ((), node) if not path else None  # not found: blame the document


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def _line_map(node, path=(), out=None, problems=None, ancestors=()) -> dict[tuple, int]:
    """Map every key path of a composed YAML node tree to its 1-based line.

    Keys repeated in one mapping (which YAML loaders silently overwrite) and aliases to a
    node that contains them (a recursive anchor) are appended to ``problems`` as
    ``(path, line, what)``.
    """
    out = {} if out is None else out
    problems = [] if problems is None else problems
    out[path] = node.start_mark.line + 1
    if id(node) in ancestors:
        problems.append((path, out[path], "the alias refers to a mapping or list that "
                         "contains it; expected a tree of keys (no recursive anchors)"))
        return out
    ancestors = ancestors + (id(node),)
    if isinstance(node, yaml.MappingNode):
        seen: dict[str, int] = {}
        for key, value in node.value:
            if key.tag == "tag:yaml.org,2002:merge" or not isinstance(key, yaml.ScalarNode):
                continue
            sub = path + (key.value,)
            line = key.start_mark.line + 1
            if key.value in seen:
                problems.append(
                    (sub, line, f"duplicate key (first given at line {seen[key.value]}); "
                     "expected each key once")
                )
            seen.setdefault(key.value, line)
            _line_map(value, sub, out, problems, ancestors)
            out[sub] = line
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _line_map(item, path + (i,), out, problems, ancestors)
    return out


def _format_loc(loc: tuple) -> str:
    text = ""
    for part in loc:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            text += ("." if text else "") + str(part)
    return text or "(top level)"


def _yaml_repr(value) -> str:
    """A scalar as the plan's author wrote it (``null``, ``true``, ``'five'``, ``2027-03-08``)."""
    if value is None:
        return "null (an empty value)"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, _dt.date):  # and datetimes
        return value.isoformat(sep=" ") if isinstance(value, _dt.datetime) else value.isoformat()
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


# ----------------------------------------------------------------- the schema at a location


def _unwrap(tp):
    """Strip ``Annotated`` and ``None`` from an annotation."""
    while True:
        origin = typing.get_origin(tp)
        if origin is typing.Annotated:
            tp = typing.get_args(tp)[0]
            continue
        if origin in (typing.Union, types.UnionType):
            args = [a for a in typing.get_args(tp) if a is not type(None)]
            if len(args) == 1:
                tp = args[0]
                continue
        return tp


def _is_model(tp) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def _step(tp, part):
    """The annotation one key or index below ``tp``, or None if ``part`` is not there."""
    tp = _unwrap(tp)
    origin = typing.get_origin(tp)
    if _is_model(tp):
        field = tp.model_fields.get(part) if isinstance(part, str) else None
        return None if field is None else field.annotation
    if origin is list and isinstance(part, int):
        return typing.get_args(tp)[0]
    if origin is dict and isinstance(part, str):
        return typing.get_args(tp)[1]
    if origin in (typing.Union, types.UnionType) and isinstance(part, str):
        members = [m for m in map(_unwrap, typing.get_args(tp)) if _is_model(m)]
        for member in members:  # a discriminator tag (the disturbance's kind)
            kind = member.model_fields.get("kind")
            if kind is not None and part in typing.get_args(kind.annotation):
                return member
        for member in members:  # a key of the union's members
            if part in member.model_fields:
                return member.model_fields[part].annotation
    return None


def _schema_at(loc: tuple):
    """The annotation at a pydantic location (with its union tags), or None if unknown."""
    tp = Plan
    for part in loc:
        tp = _step(tp, part)
        if tp is None:
            return None
    return tp


def _field(raw_loc: tuple):
    """The model and field at the end of a raw pydantic location, if any."""
    if not raw_loc:
        return None, None
    parent = _unwrap(_schema_at(raw_loc[:-1]))
    if not _is_model(parent):
        return None, None
    return parent, parent.model_fields.get(raw_loc[-1])


def _kinds(tp) -> list[str]:
    """The ``kind`` tags of a discriminated union."""
    out = []
    for member in typing.get_args(_unwrap(tp)):
        member = _unwrap(member)
        if _is_model(member) and "kind" in member.model_fields:
            out.extend(typing.get_args(member.model_fields["kind"].annotation))
    return out


# ----------------------------------------------------------------- messages


def _describe(error: dict, raw_loc: tuple) -> tuple[str, tuple]:
    """One error's text (what was wrong; what is expected) and any key appended to its loc."""
    kind = error["type"]
    msg = error["msg"]
    got = error.get("input")
    model, field = _field(raw_loc)
    key = raw_loc[-1] if raw_loc else None

    if kind == "extra_forbidden":
        text = f"unknown key {key!r} (misspelled, or a unit the plan language does not use)"
        if model is not None:
            known = list(model.model_fields)
            near = difflib.get_close_matches(str(key), known, n=2, cutoff=0.6)
            if near:
                text += "; did you mean " + " or ".join(repr(k) for k in near) + "?"
            else:
                text += "; expected one of " + ", ".join(known)
        return text, ()
    if kind == "missing":
        text = "missing key"
        if field is not None and field.description:
            text += f"; expected {key}: {field.description.rstrip('.')}"
        return text, ()
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        tag = error["ctx"]["discriminator"].strip("'")
        allowed = ", ".join(_kinds(_schema_at(raw_loc)))
        if kind == "union_tag_invalid":
            what = f"unknown {raw_loc[-1]} {tag} {error['ctx']['tag']!r}"
        else:
            what = "missing key"
        return f"{what}; expected {tag}: one of {allowed}", (tag,)
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        return f"got {_yaml_repr(got)}; expected a mapping of keys (key: value)", ()

    if msg.startswith("Value error, "):  # a validator's own message, maybe "sub.key: text"
        text, extra = msg[len("Value error, ") :], ()
        sub = _KEY_PATH.match(text)
        if sub:
            path = tuple(int(i) if i else name for name, i in _PATH_PART.findall(sub[1]))
            if _schema_at(raw_loc + path) is not None:
                text, extra = sub[2], path
        if "got " not in text and got is not None and not isinstance(got, dict | list | BaseModel):
            text += f" (got {_yaml_repr(got)})"
        return text, extra

    if kind in ("too_short", "too_long"):
        ctx = error["ctx"]
        bound = ("at least", ctx.get("min_length")) if kind == "too_short" else (
            "at most", ctx.get("max_length"))
        return f"got {ctx['actual_length']} item(s); expected {bound[0]} {bound[1]}", ()
    if kind == "string_too_long":
        return (f"got a text of {len(got):,} characters; expected at most "
                f"{error['ctx']['max_length']:,}"), ()
    about = f" ({field.description.rstrip('.')})" if field is not None and field.description else ""
    if kind in ("float_type", "int_type") and isinstance(got, bool):
        number = "a number" if kind == "float_type" else "a whole number"
        return f"got {_yaml_repr(got)}, a boolean, not a number; expected {number}{about}", ()
    if kind == "bool_type":
        return f"got {_yaml_repr(got)}; expected true or false{about}", ()
    if kind == "string_type" and isinstance(got, bool):
        return (f"got {_yaml_repr(got)}, which YAML reads as a boolean (yes, no, on, off, true, "
                f"false); expected a text: quote it{about}"), ()
    if kind == "string_type" and isinstance(got, int | float | _dt.date):
        return f"got {_yaml_repr(got)}, not a text; expected a text: quote it{about}", ()
    if kind == "date_type":
        if isinstance(got, str):
            what = f"got {_yaml_repr(got)}, a quoted text"
        elif isinstance(got, _dt.datetime):
            what = f"got {_yaml_repr(got)}, a date and a time"
        else:
            what = f"got {_yaml_repr(got)}"
        return f"{what}; expected a date, YYYY-MM-DD unquoted{about}", ()
    expected = msg[len("Input should be ") :] if msg.startswith("Input should be ") else msg
    if kind.endswith("_parsing"):
        expected = expected.split(", ")[0]  # "unable to parse string as a number": got says it
    if kind in _BOUND_TYPES:
        expected = "a value " + expected
    text = f"got {_yaml_repr(got)}; expected {expected}"
    if field is not None and field.description and kind not in _BOUND_TYPES | {"literal_error"}:
        text += f" ({field.description.rstrip('.')})"
    return text, ()


def _clean_loc(loc: tuple) -> tuple:
    """Drop pydantic's discriminator tags (``frequency_step``) from a location."""
    parts = []
    for i, part in enumerate(loc):
        if i > 0 and loc[i - 1] == "disturbance" and isinstance(part, str) and part in _kinds(
            _schema_at(loc[:i])
        ):
            continue
        parts.append(part)
    return tuple(parts)


def _shape(data) -> str:
    if isinstance(data, list):
        return "a YAML list"
    if isinstance(data, str):
        return "a YAML string"
    if isinstance(data, int | float) and not isinstance(data, bool):
        return f"a YAML number ({_yaml_repr(data)})"
    return f"a YAML scalar ({_yaml_repr(data)})"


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
