"""Read a plan file into a :class:`~campaign.plan.schema.Plan`, with one-line errors.

Every error is one line, ``file:line: key.path: what was wrong; what is expected``. A
validator of :mod:`~campaign.plan.schema` may start its message with a key path relative to
its model (``characteristics.table.stroke_mm: ...``): the error is then located at that key.
"""

from __future__ import annotations

import datetime as _dt
import difflib
import hashlib
import re
import types
import typing
from pathlib import Path

import yaml
from pydantic import BaseModel, ValidationError

from ..errors import PlanError
from .schema import Plan

_REQUIRED_SECTIONS = "campaign, unit, governor, servo and tests"
_KEY_PATH = re.compile(r"^([A-Za-z_]\w*(?:\.[A-Za-z_]\w*|\[\d+\])*): (.+)$")
_PATH_PART = re.compile(r"\.?([A-Za-z_]\w*)|\[(\d+)\]")
_BOUND_TYPES = {"greater_than", "greater_than_equal", "less_than", "less_than_equal"}
_FAST_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml when installed


class _BadScalar(Exception):
    """A scalar YAML resolves to a type but cannot build (``2027-13-45``, ``!!int abc``)."""


def _parse(text: str, loader_class):
    """One parse: the node tree (for the lines) and the data built from it.

    Raises ``yaml.YAMLError`` for a syntax error and ``_BadScalar(path, node, exc)`` for a
    scalar that cannot be built.
    """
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
    if isinstance(value, _dt.date):
        return value.isoformat()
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
    try:
        try:
            node, data = _parse(text, _FAST_LOADER)
        except yaml.YAMLError:  # parse again with the Python parser: its messages say more
            node, data = _parse(text, yaml.SafeLoader)
    except _BadScalar as bad:
        path, scalar, exc = bad.args
        tag = scalar.tag.rsplit(":", 1)[-1]
        kind = {"timestamp": "a date", "int": "an integer", "float": "a number"}.get(tag, tag)
        hint = " (YYYY-MM-DD)" if tag == "timestamp" else ""
        raise PlanError(_one_line(
            f"{source}:{scalar.start_mark.line + 1}: {_format_loc(path)}: got "
            f"{scalar.value!r}, which YAML cannot read as {kind} ({exc}); expected {kind}{hint}"
        )) from None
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
        The plan's YAML file.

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
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise PlanError(f"{path}: no such plan file; expected the path of a plan's YAML file") from None
    except IsADirectoryError:
        raise PlanError(f"{path}: is a folder; expected the path of a plan's YAML file") from None
    except UnicodeDecodeError as exc:
        raise PlanError(
            f"{path}: cannot read the plan: byte {exc.start} is not UTF-8; expected a UTF-8 text file"
        ) from None
    except OSError as exc:
        raise PlanError(_one_line(f"{path}: cannot read the plan ({exc.strerror or exc})")) from None
    return parse_plan(text, source=str(path))


def plan_checksum(path: str | Path) -> str:
    """SHA-256 of a plan file's bytes."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
