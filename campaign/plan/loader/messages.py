"""A validation error told in one line: the schema at its location, what was wrong and what
is expected."""

from __future__ import annotations

import datetime as _dt
import difflib
import re
import types
import typing

from pydantic import BaseModel

from ..schema import Plan

_KEY_PATH = re.compile(r"^([A-Za-z_]\w*(?:\.[A-Za-z_]\w*|\[\d+\])*): (.+)$")
_PATH_PART = re.compile(r"\.?([A-Za-z_]\w*)|\[(\d+)\]")
_BOUND_TYPES = {"greater_than", "greater_than_equal", "less_than", "less_than_equal"}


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
