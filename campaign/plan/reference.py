"""The plan format's reference, generated from the pydantic models (``docs/plan-format.md``).

``python -m campaign.plan.reference > docs/plan-format.md`` rewrites it; a test checks that
the committed file is up to date.
"""

from __future__ import annotations

import types
import typing

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from . import schema

INTRO = """# The plan format

A plan is one YAML file that describes a whole test campaign: the preparation data of the
unit, the governor and servomotor settings, the bench's island and PSS emulation, the
model's extensions, the steady-state points and the numbered tests. `campaign plan PLAN`
validates it; a misspelled key, a wrong type or a value out of range is reported with the
file, the line and the key.

Every key carries its unit in its name. Per unit is a unit, with one base per quantity:

| quantity | base |
| --- | --- |
| power, droop, load steps, `dpm_dw`, damping | rated turbine power `unit.rated_turbine_power_mw` |
| frequency, speed | rated frequency `unit.rated_frequency_hz` |
| head | rated net head `unit.rated_net_head_m` |
| flow | rated flow `unit.rated_flow_m3s` |
| gate (stroke), PID output | 0 pu at `unit.stroke_closed_mm`, 1 pu at `unit.stroke_open_mm` |
| generator inertia and reactances | rated MVA `unit.rated_mva` (converted by the simulator) |
| PSS voltage deviation | rated terminal voltage |

`plans/example.yaml` is a complete example. The sections and their keys follow; a key
without a default is required.

## What is checked when the plan loads

Everything a later command (`run`, `validate`, `report`) needs is checked by `campaign plan`,
so that no later command fails on a value the plan accepted:

- **Types, strictly.** A number is a number: `true`, `yes` or `'2.0'` are refused where a
  number is expected (`1e-3` written without quotes is a number); `true`/`false` where a
  yes-or-no is expected; a name is a text (quote `'1'` or `'NO'`); a date is an unquoted
  `YYYY-MM-DD`.
- **Ranges.** Every number lies within the physical range of its key (the *range* column
  below; `[a, b]` includes the ends, `(a, b]` excludes `a`); NaN and infinity are refused.
- **Texts.** Names and titles are printable text on one line (no control characters), of at
  most 200 characters; an anticipated result's text at most 2000. A disturbance file is
  relative to the plan's folder and stays inside it.
- **Cross-field checks.** The rated turbine power is 0.5 to 2 times rho g Qr Hr eta and 0.2
  to 2 times the rated MVA; gross heads are 0.2 to 2 times the rated net head; each test's
  record holds at least 3 samples before the disturbance and 3 from it on, at most
  2,000,000 samples and 20,000,000 integration steps; the filter's cut-off, a sweep's end
  and a sinus' frequency are below the record's Nyquist frequency
  (`simulation.sample_rate_hz / 2`); a sinus lasts at least 2 periods; an anticipated
  result names a metric the analysis computes, on a signal it is computed on, for a test of
  its kind; a load step leaves a positive load.
- **Size.** A plan file is at most 4 MB, checked before it is read, and UTF-8 text; it
  expands to at most 100,000 keys, values and list items (aliases count each time they are
  used) and nests at most 32 levels deep.

An operating point the unit cannot reach is found by `campaign plan` when it computes each
test's initial conditions.
"""


def _type_name(annotation) -> str:
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _type_name(typing.get_args(annotation)[0])
    if origin is typing.Literal:
        return " \\| ".join(f"`{a}`" for a in typing.get_args(annotation))
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        if all(isinstance(a, type) and issubclass(a, BaseModel) for a in args) and len(args) > 1:
            return "one of: " + ", ".join(f"[{a.__name__}](#{a.__name__.lower()})" for a in args)
        return " or ".join(_type_name(a) for a in args)
    if origin in (list, tuple):
        (arg, *_) = typing.get_args(annotation) or (typing.Any,)
        return f"list of {_type_name(arg)}"
    if origin is dict:
        key, value = typing.get_args(annotation)
        return f"mapping {_type_name(key)} -> {_type_name(value)}"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return f"[{annotation.__name__}](#{annotation.__name__.lower()})"
    return getattr(annotation, "__name__", str(annotation))


_BOUNDS = {"ge": ("[", None), "gt": ("(", None), "le": (None, "]"), "lt": (None, ")")}


def _constraints(metadata) -> dict:
    """The bounds and the longest length among pydantic metadata (annotated_types)."""
    out = {}
    for m in metadata:
        for name in ("ge", "gt", "le", "lt", "max_length"):
            value = getattr(m, name, None)
            if value is not None:
                out[name] = value
        if hasattr(m, "metadata"):  # a FieldInfo inside Annotated
            out.update(_constraints(m.metadata))
    return out


def _number(x) -> str:
    return f"{x:g}" if isinstance(x, int | float) else str(x)


def _interval(c: dict) -> str:
    lo = ("[", c["ge"]) if "ge" in c else ("(", c["gt"]) if "gt" in c else None
    hi = (c["le"], "]") if "le" in c else (c["lt"], ")") if "lt" in c else None
    if lo and hi:
        return f"{lo[0]}{_number(lo[1])}, {_number(hi[0])}{hi[1]}"
    if lo:
        return (">= " if lo[0] == "[" else "> ") + _number(lo[1])
    if hi:
        return ("<= " if hi[1] == "]" else "< ") + _number(hi[0])
    return ""


def _range(field) -> str:
    """A key's accepted range: its bounds, a list's items' bounds and length, a text's length."""
    own = _constraints(field.metadata)
    annotation = field.annotation
    while True:  # strip Optional and Annotated, collecting their constraints
        origin = typing.get_origin(annotation)
        if origin is typing.Annotated:
            own.update(_constraints(typing.get_args(annotation)[1:]))
            annotation = typing.get_args(annotation)[0]
        elif origin in (typing.Union, types.UnionType):
            args = [a for a in typing.get_args(annotation) if a is not type(None)]
            if len(args) != 1:
                break
            annotation = args[0]
        else:
            break
    parts = []
    if typing.get_origin(annotation) is list:
        (item,) = typing.get_args(annotation)
        inner = _constraints(typing.get_args(item)[1:]) if typing.get_origin(item) is \
            typing.Annotated else {}
        if _interval(inner):
            parts.append(f"each {_interval(inner)}")
        if "max_length" in own:
            parts.append(f"at most {_number(own['max_length'])} items")
    elif annotation is str:
        if "max_length" in own:
            parts.append(f"at most {_number(own['max_length'])} characters")
    elif _interval(own):
        parts.append(_interval(own))
    return "; ".join(parts)


def _models(annotation, seen: list) -> None:
    origin = typing.get_origin(annotation)
    if origin is not None:
        for arg in typing.get_args(annotation):
            _models(arg, seen)
        return
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        if annotation in seen:
            return
        seen.append(annotation)
        for field in annotation.model_fields.values():
            _models(field.annotation, seen)


def _default(field) -> str:
    if field.is_required():
        return "required"
    if field.default_factory is not None:
        value = field.default_factory()
        if isinstance(value, BaseModel):
            return "defaults"
        return f"`{value!r}`"
    if field.default is PydanticUndefined:
        return "required"
    if field.default is None:
        return "none"
    return f"`{field.default!r}`"


def plan_format_markdown() -> str:
    """The plan format's reference in Markdown."""
    seen: list = []
    _models(schema.Plan, seen)
    lines = [INTRO]
    for model in seen:
        lines.append(f"## {model.__name__}\n")
        doc = (model.__doc__ or "").strip()
        if doc:
            lines.append(doc + "\n")
        lines.append("| key | type | range | default | meaning |")
        lines.append("| --- | --- | --- | --- | --- |")
        for name, field in model.model_fields.items():
            desc = (field.description or "").replace("|", "\\|")
            lines.append(f"| `{name}` | {_type_name(field.annotation)} | {_range(field)} | "
                         f"{_default(field)} | {desc} |")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


if __name__ == "__main__":  # pragma: no cover
    print(plan_format_markdown(), end="")
