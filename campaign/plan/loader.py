"""Read a plan file into a :class:`~campaign.plan.schema.Plan`, with one-line errors."""

from __future__ import annotations

import hashlib
from pathlib import Path

import yaml
from pydantic import ValidationError

from ..errors import PlanError
from .schema import Plan


def _line_map(node, path=(), out=None) -> dict[tuple, int]:
    """Map every key path of a composed YAML node tree to its 1-based line."""
    out = {} if out is None else out
    out[path] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            sub = path + (key.value,)
            out[sub] = key.start_mark.line + 1
            _line_map(value, sub, out)
            out[sub] = key.start_mark.line + 1
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _line_map(item, path + (i,), out)
    return out


def _format_loc(loc: tuple) -> str:
    text = ""
    for part in loc:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            text += ("." if text else "") + str(part)
    return text or "(top level)"


def _describe(error: dict) -> str:
    msg = error["msg"]
    if error["type"] == "extra_forbidden":
        return "unknown key (misspelled, or a unit the plan language does not use)"
    if error["type"] == "missing":
        return "missing key"
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    got = error.get("input")
    if error["type"] not in ("missing",) and not isinstance(got, dict | list) and got is not None:
        msg += f" (got {got!r})"
    return msg


def _clean_loc(loc: tuple) -> tuple:
    """Drop pydantic's discriminator tags (``frequency_step``) from a location."""
    parts = []
    for i, part in enumerate(loc):
        if i > 0 and loc[i - 1] == "disturbance" and isinstance(part, str) and part in (
            "frequency_step",
            "frequency_ramp",
            "frequency_sweep",
            "sinus",
            "gate_ramp",
            "load_step",
            "file",
        ):
            continue
        parts.append(part)
    return tuple(parts)


def parse_plan(text: str, source: str = "<plan>") -> Plan:
    """Parse and validate the YAML text of a plan.

    Raises
    ------
    PlanError
        With one line: ``source:line: key.path: what was wrong``.
    """
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f":{mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise PlanError(f"{source}{where}: YAML syntax error: {problem}") from None
    if not isinstance(data, dict):
        raise PlanError(f"{source}: a plan is a YAML mapping with 'campaign', 'unit', ... keys")
    lines = _line_map(node) if node is not None else {}
    try:
        return Plan.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = _clean_loc(tuple(err["loc"]))
        line = None
        for n in range(len(loc), -1, -1):
            if loc[:n] in lines:
                line = lines[loc[:n]]
                break
        where = f":{line}" if line is not None else ""
        more = f" (and {len(exc.errors()) - 1} more)" if len(exc.errors()) > 1 else ""
        raise PlanError(f"{source}{where}: {_format_loc(loc)}: {_describe(err)}{more}") from None


def load_plan(path: str | Path) -> Plan:
    """Read and validate a plan file.

    Parameters
    ----------
    path : str or Path
        The plan's YAML file.

    Returns
    -------
    Plan
        The validated plan; relative file names in it are relative to the file's folder
        (see :func:`plan_folder`).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise PlanError(f"{path}: no such plan file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise PlanError(f"{path}: cannot read the plan ({exc})") from None
    plan = parse_plan(text, source=str(path))
    return plan


def plan_checksum(path: str | Path) -> str:
    """SHA-256 of a plan file's bytes."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
