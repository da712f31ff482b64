"""The plan's YAML document: parsed with the values it expands to and its depth bounded
before anything is built, its scalars checked, and its key paths mapped to their lines."""

from __future__ import annotations

import re
from dataclasses import dataclass

import yaml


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
        merged: set[str] = set()  # keys a merge (<<: *anchor) brought, which a key may override
        for key, value in node.value:
            if key.tag == "tag:yaml.org,2002:merge" or not isinstance(key, yaml.ScalarNode):
                continue
            sub = path + (key.value,)
            line = key.start_mark.line + 1
            # the loader flattens a merge into the mapping: its keys lie outside the mapping
            if not node.start_mark.index <= key.start_mark.index < node.end_mark.index:
                merged.add(key.value)
            elif key.value in merged:
                merged.discard(key.value)
                seen[key.value] = line
            if key.value in seen and seen[key.value] != line:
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
