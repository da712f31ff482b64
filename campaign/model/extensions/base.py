"""What a model extension declares, in one place: see :class:`Extension`.

An extension is a physical effect the plan's baseline model leaves out (a servomotor dead
time, a backlash, an elastic water column...). Its file declares its plan key, its slots in the
simulator's packed parameters with their per-unit packing, its states with their steady-state
values, the step functions the compiled loop calls at one named point of the loop, its neutral
and "on" values, its rows of the report's settings table and its linearisation. The registry
(:mod:`campaign.model.extensions`) lists the files; the plan's ``extensions`` section, the
packed layout, the generated loop, the plan docs, the report and the generic tests derive from
it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict

POINTS = (
    "governor_frequency",
    "servo_command",
    "gate_to_water",
    "head",
    "conduit",
    "measured_power",
)
"""The named points of the loop where an extension acts, in the loop's order:

``governor_frequency``
    ``step(q, s, dt, f) -> f``: the frequency signal into the governor, after its transducer.
``servo_command``
    ``step(q, s, dt, u) -> u``: the command on its way from the PID output to the servomotor.
``gate_to_water``
    ``step(q, s, dt, gate) -> gate``: the stroke the water sees, from the servomotor's.
``head``
    ``step(q, s, dt, h) -> h``: the head at the penstock's inlet, from the gross head (upstream
    and downstream levels); then ``advance(q, s, dt, q_in, q_t)`` with the penstock's inlet
    flow and the turbine's flow of the step.
``conduit``
    replaces the rigid water column while ``active(q)``: ``output(q, s, qg) -> (head, flow)``
    at the turbine for the gate's flow coefficient ``qg``, and ``advance(q, s, dt, h_in, qg) ->
    q_in``, the inlet flow after the step.
``measured_power``
    ``step(q, s, dt, pe) -> pe``: the electric power as the bench's transducer gives it.

``q`` is the extension's own packed parameters (its :attr:`Extension.slots` in order, a tuple
in the loop, so that they stay in registers), ``s`` its own states: a state array, changed in
place (a ring buffer, the segments of a column), or, for an extension that declares
:attr:`Extension.scalars`, a tuple of floats that the loop keeps in local variables (in
registers, not loaded from and stored to memory at every step). Such an extension's functions
return the new tuple as well: ``step(q, s, dt, x) -> (s, x)``, the head's ``advance(q, s, dt,
q_in, q_t) -> s`` and the conduit's ``advance(q, s, dt, h_in, qg) -> (s, q_in)``. A point's
step functions chain in the registry's order. At any point but the conduit, an optional
``active(q) -> bool`` says whether the extension is on: the loop computes it once and calls
the others only when it is (``active`` must be false only where they are the identity, so
that an extension switched off costs nothing and changes nothing).
"""

IGNORED = "ignored in linearisation"
"""The :attr:`Extension.linear` of an extension the linear model leaves out."""


class Section(BaseModel):
    """Base of an extension's plan section: strict, like every section of the plan."""

    # strict: a boolean is not a number, a text is not a number, a number is not a text
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, strict=True)


@dataclass
class Packing:
    """What an extension's packing reads: the plan, the step and the test's steady state.

    The conduit's share of friction and the steady head at the penstock's inlet change as
    extensions take their part (a surge tank takes the tunnel's), in the registry's order.
    """

    plan: Any
    test: Any
    dt_s: float
    gross_head_pu: float
    stroke_pu: float
    flow_pu: float
    head_pu: float
    power_pu: float
    water_starting_time_s: float
    penstock_loss_pu: float
    inlet_head_pu: float


@dataclass(frozen=True)
class Extension:
    """One model extension.

    Attributes
    ----------
    key : str
        Its key in the plan's ``extensions`` section, with its unit (``servo_dead_time_s``).
    annotation : type
        The key's type: a float (off at 0) or an optional section (off when absent).
    field : pydantic FieldInfo
        Default, bounds and description of the key.
    slots : tuple of str
        Names of its entries in the packed parameters (unique across the registry).
    pack : callable
        ``pack(value, packing) -> tuple of float``, one per slot, per unit; ``value`` is the
        plan's (``None`` or the neutral value when off). Every slot is filled.
    point : str
        Where it acts in the loop (one of :data:`POINTS`).
    functions : dict
        Its step functions at that point, by role (``step``, ``advance``, ``active``,
        ``output``; see :data:`POINTS`), marked with :func:`campaign.model.jit.compiled`.
    initial_state : callable
        ``initial_state(packed, packing) -> ndarray``: its states at the steady state, from its
        packed slots (a dict by slot name); one value per name of :attr:`scalars` if it has
        them.
    scalars : tuple of str
        Names of its scalar states, if its states are a few floats (a lag's output, a level):
        the loop passes them as a tuple ``s`` and keeps them in local variables (see
        :data:`POINTS`). Empty for a state array.
    neutral, on : object
        A value of its key that leaves the baseline model exactly as it is, and one that
        changes the traces (for the generic tests).
    settings : callable
        ``settings(value, plan) -> list of (setting, value text, unit)``: its rows of the
        report's settings tables when it is on (the servomotor's table for the points
        ``servo_command`` and ``gate_to_water``, the governor's for ``governor_frequency``,
        a table of model extensions for the others).
    linear : dict or str
        ``{"governor_frequency": tf, ...}`` with ``tf(value) -> (num, den)`` in s, or
        :data:`IGNORED`.
    check : callable, optional
        ``check(value, plan) -> str or None``: a cross-section check (with the unit's data),
        the message naming the key when it fails.
    diagram : callable, optional
        ``diagram(value, plan) -> str``: the text of its block in the report's block diagram
        of its point when it is on (the governor's for ``governor_frequency``, the
        servomotor's for ``servo_command`` and ``gate_to_water``); none if absent.
    describe : str
        One line for the plan docs and the report: what it models.
    """

    key: str
    annotation: Any
    field: Any
    slots: tuple[str, ...]
    pack: Callable
    point: str
    functions: dict[str, Callable]
    initial_state: Callable
    neutral: Any
    on: Any
    settings: Callable
    linear: dict | str
    describe: str
    check: Callable | None = None
    diagram: Callable | None = None
    scalars: tuple[str, ...] = ()
    extra: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.point not in POINTS:
            raise ValueError(f"extension {self.key}: point {self.point!r} is not one of {POINTS}")
        need = {"conduit": {"active", "output", "advance"}, "head": {"step", "advance"}}.get(
            self.point, {"step"})
        given = set(self.functions)
        # a conduit may advance in sub-steps of its own: sub_stepped(q), decided before the
        # loop, says when the kernel calls advance_sub_steps instead of advance
        optional = {"active"} | ({"sub_stepped", "advance_sub_steps"}
                                 if self.point == "conduit" else set())
        if not need <= given or given - need - optional:
            raise ValueError(f"extension {self.key}: functions {sorted(self.functions)} at "
                             f"point {self.point}; expected {sorted(need)}")

    def is_on(self, value) -> bool:
        """Whether the plan's ``value`` of the key switches the extension on."""
        return value is not None and value != 0


def lag_tf(time_constant_s: float):
    """1 / (1 + T s) as (num, den) in s, or 1 without a lag (an extension's ``linear``)."""
    if time_constant_s <= 0:
        return np.array([1.0]), np.array([1.0])
    return np.array([1.0]), np.array([time_constant_s, 1.0])


def no_state(packed: dict, packing: Packing) -> np.ndarray:
    """The :attr:`Extension.initial_state` of a stateless extension."""
    return np.zeros(0)
