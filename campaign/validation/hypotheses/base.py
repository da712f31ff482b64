"""What a hypothesis declares, in one place: see :class:`Hypothesis`.

A hypothesis is a way the unit can differ from the plan's model: a model extension switched
on (a dead time, a backlash...) or a plan value that is wrong (a rate limit, Tw...). Its file
declares its fit parameters with their physical bounds (the diagnosis and the calibration use
the same), the signature it leaves in the residuals, the tests that identify it, the sentence
of evidence the validation prints, and ``apply``, which goes through the plan's validation.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ...procedures import procedure


@dataclass(frozen=True)
class Parameter:
    """A fitted parameter: its name with its unit, physical bounds and a starting value.

    ``start(plan)`` gives the starting value (clipped into the bounds); ``path`` is the
    plan's ``(section, key)`` when the parameter is a value of the plan itself.
    """

    name: str
    lower: float
    upper: float
    start: Callable
    description: str
    identified_by: str = ""
    path: tuple[str, str] | None = None
    edge_ok: bool = False
    """A value at a bound of the range is a structure, not a fit that stopped there (the ends
    of a share between two structures)."""
    consistent: bool = True
    """Whether each identifying test's own estimate must agree with the joint value (a
    parameter that only shapes how a response settles, a level's lag, is known too loosely
    from one test to be checked so)."""
    grid_points: int | None = None
    """Points of the global search's grid over the range, if not the default for the
    hypothesis' number of parameters (a resonance's parameter, whose misfit has a minimum at
    each mode of the plant, needs a finer grid)."""
    neutral: Callable | float | None = None
    """The value at which the hypothesis is absent (the plan unchanged): a number, or
    ``neutral(plan)``; None for a parameter that only shapes the cause (a level's lag). A
    cause is significant when one of its parameters is away from its neutral value by
    several of its honest uncertainties."""

    def neutral_value(self, plan) -> float | None:
        """The neutral value for ``plan`` (None for a shape parameter)."""
        if self.neutral is None:
            return None
        return float(self.neutral(plan) if callable(self.neutral) else self.neutral)


@dataclass(frozen=True)
class Hypothesis:
    """A named cause of a difference between the plan's model and the unit.

    ``apply(plan, values)`` returns the plan with the cause in it (validated as a loaded plan
    is); ``evidence(plan, traces, sims, values, tests)`` a sentence of what the measurements
    show that the plan's model does not, or None (then the signature is said); ``plausible``
    see below. Every function is module-level, so that a hypothesis travels to the
    diagnosis' worker processes.
    """

    name: str
    parameters: tuple[Parameter, ...]
    apply: Callable
    signature: str
    identified_by: str
    evidence: Callable | None = None
    plausible: Callable | None = None
    """``plausible(plan, traces, values, tests) -> str or None``: why fitted ``values`` are
    physically implausible given the recordings (a rate limit the recorded gate speed never
    reaches), or None; the diagnosis names no implausible cause."""
    delays: tuple[str, ...] = ()
    """The recorded signals the cause makes lag the model's (a transducer lag the power, a
    dead time the stroke): the cause contradicts the data where the measured signal leads."""
    calibrates: str = ""
    """What of the base model it calibrates (``'the turbine's characteristic'``), when it is
    a correction of the plan's data rather than a structure the model lacks: the modelling
    choices the methodology leaves open make every model differ from the unit by a few per
    cent there, so the diagnosis names it only when the plan's model is beyond its
    tolerance."""

    seeds: Callable | None = None
    """``seeds(plan, traces, tests) -> list of dict``: starting points of the global search
    read from the recordings (a mass oscillation's period), besides the grid over the
    ranges; for a cause whose misfit has a minimum at each of many values (a period slipping
    by whole cycles over a long record) that a coarse grid steps over."""

    def start(self, plan) -> dict:
        return {p.name: float(np.clip(p.start(plan), p.lower, p.upper)) for p in self.parameters}


def with_values(plan, section: str, **changes):
    """``plan`` with keys of one section changed, validated as a loaded plan would be.

    The section is validated again (its bounds and its own checks), then the plan's checks
    across sections; a value they refuse raises ``ValueError`` naming the key.
    """
    old = getattr(plan, section)
    new = type(old).model_validate({**old.model_dump(), **changes})
    out = plan.model_copy(update={section: new})
    out._check()
    return out


def with_extension(plan, key: str, value):
    """``plan`` with the extension ``key`` set to ``value`` (validated)."""
    return with_values(plan, "extensions", **{key: value})


def step_like(test) -> bool:
    """Tests whose step figures are evidence (a level before and after): their procedure's
    :attr:`~campaign.procedures.Procedure.step_evidence` (not a file's, which the analysis
    still analyses as a step)."""
    return procedure(test.disturbance).step_evidence


def tests_list(numbers) -> str:
    """``Test #4`` or ``Tests #1, #4 and #5``."""
    numbers = sorted(numbers)
    if not numbers:
        return ""
    if len(numbers) == 1:
        return f"Test #{numbers[0]}"
    return "Tests " + ", ".join(f"#{n}" for n in numbers[:-1]) + f" and #{numbers[-1]}"


def step_rows(plan, traces, sims, tests, measure) -> list[str]:
    """``measure(trace, sim, test, n)`` over the step-like tests with gate and power recorded."""
    rows = []
    for n in tests:
        test, tr = plan.test(n), traces[n]
        if not step_like(test) or "TU_pelec" not in tr.signals or "gate" not in tr.signals:
            continue
        row = measure(tr, sims[n], test, n)
        if row:
            rows.append(row)
    return rows


def finite(*values) -> bool:
    return all(math.isfinite(v) for v in values)
