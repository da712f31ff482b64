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
        lines.append("| key | type | default | meaning |")
        lines.append("| --- | --- | --- | --- |")
        for name, field in model.model_fields.items():
            desc = (field.description or "").replace("|", "\\|")
            lines.append(f"| `{name}` | {_type_name(field.annotation)} | {_default(field)} | {desc} |")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


if __name__ == "__main__":  # pragma: no cover
    print(plan_format_markdown(), end="")
