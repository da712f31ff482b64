"""Linkage backlash between the servomotor and the wicket gates (lost motion)."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from ..blocks import backlash
from ..jit import compiled
from .base import IGNORED, Extension

WIDTH = 0  # slot: the backlash's total width [pu stroke]


@compiled
def step(q, s, dt, gate):
    """The stroke the water sees; ``s`` is (its value from the step before,)."""
    seen = backlash(gate, s[0], q[WIDTH]) if q[WIDTH] > 0.0 else gate
    return (seen,), seen


@compiled
def active(q):
    """With a width: without, :func:`step` is the identity."""
    return q[WIDTH] > 0.0


EXTENSION = Extension(
    key="backlash_pu",
    annotation=float,
    field=Field(0.0, ge=0, le=0.5,
                description="Linkage backlash between servomotor and wicket gates [pu stroke]."),
    slots=("BACKLASH",),
    pack=lambda value, k: (value,),
    point="gate_to_water",
    functions={"step": step, "active": active},
    initial_state=lambda packed, k: np.array([k.stroke_pu]),
    scalars=("stroke_seen_pu",),
    neutral=0.0,
    on=0.01,
    settings=lambda v, plan: [("Linkage backlash", f"{v:g}", "pu")],
    diagram=lambda v, plan: f"backlash\n{v:g} pu",
    linear=IGNORED,
    describe="lost motion between the servomotor and the gates: the gates move only when pushed",
)
