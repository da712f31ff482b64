"""The daily planning's order: the methodology's own rules (:data:`RULES`, printed on the
first page of the planning, :mod:`campaign.report.planning`), and the sizes and heads they
compare:

1. A test with a ``day`` stays on that day; the others fill the days in the order below, each
   into the first day with room left.
2. Tests at one gross head together: the reservoir level is not a bench setting, so a day
   changes head as few times as possible. The plan's gross head (``unit.gross_head_m``, the
   level expected) first, then the other heads, the nearest to it first (a reservoir's level
   moves gradually), the lower of two as near.
3. At one head, the methodology's sequence (:data:`SEQUENCE`): the open-loop frequency
   steps, frequency ramps, gate-control ramps, the frequency sweep and the sinus (6.3), then
   the closed-loop load steps (6.4), the tests with the PSS emulation last (6.5).
4. Of one kind, the tests at the plan's governor settings first, then each other set of
   settings (feedback, gains) together ("repeat similar tests varying the controller
   gains").
5. Small to large amplitude ("start with small amplitude frequency steps and increase
   amplitudes progressively"; 6.4 likewise for the load steps), by absolute size (a step's
   amplitude, a ramp's excursion, a sweep's or sinus' crest): a +/- pair of one size
   together, the negative first ("negative and positive tests").
6. Ties by the initial power, then by the test's number: the YAML's order never matters.

Rule 1 is :func:`campaign.report.planning.plan_days`' own; rules 2-6 are :func:`order_tests`'.
"""

from __future__ import annotations

import math

from ..procedures import BY_KIND

SEQUENCE: tuple[str, ...] = (
    "frequency_step", "frequency_ramp", "gate_ramp", "frequency_sweep", "sinus",
    "file:frequency", "file:gate", "load_step", "file:load",
)
"""The methodology's sequence of disturbances at one head (sections 6.3 and 6.4): frequency
steps, frequency ramps, gate-control ramps, the sweep, the sinus, then the closed-loop load
steps; a file's signal after the kinds of what it drives. A kind not listed comes after, in
the registry's order (:data:`campaign.procedures.PROCEDURES`)."""

RULES: tuple[str, ...] = (
    "A test with a day in the plan stays on that day; the others fill the first day with "
    "room, taken in the order below.",
    "Tests at one gross head together (the reservoir level is not a bench setting): the "
    "plan's gross head first, then the other heads, the nearest first.",
    "At one head, the methodology's sequence: frequency steps, frequency ramps, gate-control "
    "ramps, sweep, sinus (6.3), load steps (6.4), PSS emulation last (6.5).",
    "Of one kind, the plan's governor settings first, then each other set of settings "
    "(feedback, gains) together.",
    "Small to large amplitude (step, ramp excursion, crest), a +/- pair of one size "
    "together, negative first.",
    "Ties by initial power, then test number.",
)
"""The planning's rules, one line each, as the printout's first page gives them (see the
module's docstring)."""


def head_m(plan, test) -> float:
    """A test's gross head [m]: its operating point's, else the unit's."""
    return float(test.operating_point.gross_head_m or plan.unit.gross_head_m)


def disturbance_size(disturbance) -> float | None:
    """A disturbance's signed size, in its own unit: a step's amplitude [pu], a ramp's
    excursion (rate x duration) [pu], a sweep's or a sinus' crest [pu]; None for a file's
    signal (its size is the file's)."""
    d = disturbance
    if getattr(d, "amplitude_pu", None) is not None:
        return float(d.amplitude_pu)
    if getattr(d, "rate_pu_per_s", None) is not None:
        return float(d.rate_pu_per_s) * float(getattr(d, "ramp_duration_s", 1.0))
    if getattr(d, "crest_pu", None) is not None:
        return float(d.crest_pu)
    return None


def _stage(test) -> int:
    d = test.disturbance
    name = f"file:{d.target}" if d.kind == "file" else d.kind
    if name in SEQUENCE:
        return SEQUENCE.index(name)
    return len(SEQUENCE) + list(BY_KIND).index(d.kind)


def governor_changes(plan, test) -> dict:
    """The settings a test changes from the plan's governor: its ``governor:`` values that
    differ, and its ``feedback`` when it is not the governor's."""
    out = {}
    if test.governor is not None:
        base = plan.governor.model_dump()
        out = {k: v for k, v in test.governor.model_dump().items()
               if v is not None and v != base.get(k)}
    if test.feedback is not None and test.feedback != plan.governor.feedback:
        out["feedback"] = test.feedback
    return out


def order_key(plan, test) -> tuple:
    """A test's place at one head by rules 3-6 (see the module's docstring): PSS emulation,
    the methodology's sequence, the settings (the plan's first), the absolute size (a
    +/- pair of one size together, negative first), the initial power, the number."""
    changes = governor_changes(plan, test)
    settings = (1, ", ".join(f"{k}={v}" for k, v in sorted(changes.items()))) if changes \
        else (0, "")
    size = disturbance_size(test.disturbance)
    magnitude = math.inf if size is None else round(abs(size), 12)
    sign = 0 if size is None or size < 0 else 1
    power = test.operating_point.power_mw
    return (int(test.pss), _stage(test), settings, magnitude, sign,
            math.inf if power is None else power, test.number)


def order_tests(plan, tests) -> list:
    """Tests in the planning's order (rules 2-6 of the module's docstring): grouped by gross
    head, the plan's gross head first, then the others by their distance from it (the lower
    of two as far), each group by :func:`order_key`. The same tests in any order give the
    same list.

    Parameters
    ----------
    plan : Plan
        The plan (its unit's gross head and governor).
    tests : iterable of Test
        The tests to order (a day's, or all of the plan's).

    Returns
    -------
    list of Test
    """
    h0 = round(float(plan.unit.gross_head_m), 3)
    groups: dict[float, list] = {}
    for t in sorted(tests, key=lambda t: order_key(plan, t)):
        groups.setdefault(round(head_m(plan, t), 3), []).append(t)
    heads = sorted(groups, key=lambda h: (abs(h - h0), h))
    return [t for h in heads for t in groups[h]]


def head_changes(plan, tests) -> int:
    """How many times the gross head changes along tests in their order."""
    heads = [round(head_m(plan, t), 3) for t in tests]
    return sum(a != b for a, b in zip(heads, heads[1:], strict=False))
