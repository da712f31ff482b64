"""The plan's own values that the validation fits: bounds and the tests that identify them.

One table for the diagnosis' hypotheses that change a plan value (a rate limit, Tw...) and
for the calibration of the plan's uncertain parameters, so that both fit within the same
bounds.
"""

from __future__ import annotations

from dataclasses import replace

from .base import Parameter


def _tw(plan):
    return plan.unit.tw_s


def _plan_value(section: str, key: str):
    return _PlanValue(section, key)


class _PlanValue:
    """The plan's present value of ``section.key`` (picklable)."""

    def __init__(self, section, key):
        self.section, self.key = section, key

    def __call__(self, plan):
        return getattr(getattr(plan, self.section), self.key)


_RESONANCE = ("the frequency sweep's resonance of the electric power (Test #2): its "
              "frequency gives the reactance, its height the damping")
_SPEED = ("an off-line island test or a test with the unit's speed varying (on the bench the "
          "unit's speed is the grid's)")

PLAN_PARAMETERS = {p.name: p for p in (
    Parameter("water_starting_time_s", 0.2, 6.0, _tw, "water starting time",
              "a gate-control ramp or any fast gate movement", ("unit", "water_starting_time_s")),
    Parameter("opening_rate_pu_per_s", 0.005, 1.0, _plan_value("servo", "opening_rate_pu_per_s"),
              "maximum opening speed", "a large negative frequency step",
              ("servo", "opening_rate_pu_per_s")),
    Parameter("closing_rate_pu_per_s", 0.005, 1.0, _plan_value("servo", "closing_rate_pu_per_s"),
              "maximum closing speed", "a large positive frequency step",
              ("servo", "closing_rate_pu_per_s")),
    Parameter("valve_time_constant_s", 0.0, 1.0, _plan_value("servo", "valve_time_constant_s"),
              "valve time constant", "the frequency sweep above 1 Hz",
              ("servo", "valve_time_constant_s")),
    Parameter("a12", -1.0, 1.0, _plan_value("unit", "a12"), "flow change with speed", _SPEED,
              ("unit", "a12")),
    Parameter("ab22", -1.0, 1.0, _plan_value("unit", "ab22"), "power change with speed", _SPEED,
              ("unit", "ab22")),
    Parameter("kp", 0.0, 20.0, _plan_value("governor", "kp"), "proportional gain",
              "any frequency step (the PID output's jump)", ("governor", "kp")),
    Parameter("ki_per_s", 0.0, 5.0, _plan_value("governor", "ki_per_s"), "integral gain",
              "a frequency step (the PID output's slope)", ("governor", "ki_per_s")),
    Parameter("dead_band_pu", 0.0, 0.005, _plan_value("governor", "dead_band_pu"),
              "frequency dead band, half width", "the +/-0.001 pu steps beside the +/-0.005 pu ones",
              ("governor", "dead_band_pu")),
    Parameter("grid_reactance_pu", 0.05, 2.0, _plan_value("grid", "reactance_pu"),
              "transformer and grid reactance [pu on rated MVA]", _RESONANCE,
              ("grid", "reactance_pu")),
    Parameter("grid_damping_pu", 0.0, 100.0, _plan_value("grid", "damping_pu"),
              "damping of the electromechanical mode [pu power / pu speed]", _RESONANCE,
              ("grid", "damping_pu")),
    Parameter("head_loss_at_rated_flow_m", 0.0, 200.0,
              _plan_value("unit", "head_loss_at_rated_flow_m"),
              "head loss of the conduits at rated flow [m]",
              "the net head recorded against the flow (a loading ramp, steady points)",
              ("unit", "head_loss_at_rated_flow_m")),
    Parameter("permanent_droop_pu", 0.0, 0.2, _plan_value("governor", "permanent_droop_pu"),
              "permanent droop", "a frequency step's steady power or gate change",
              ("governor", "permanent_droop_pu")),
)}
# a plan value's hypothesis is absent at the plan's own value; the grid's damping only shapes
# its resonance (the reactance places it)
PLAN_PARAMETERS = {name: replace(p, neutral=None if name == "grid_damping_pu" else p.start)
                   for name, p in PLAN_PARAMETERS.items()}
"""Every plan value the validation may fit, by name."""

CALIBRATED = ("water_starting_time_s", "opening_rate_pu_per_s", "closing_rate_pu_per_s",
              "valve_time_constant_s", "a12", "ab22", "kp", "ki_per_s")
"""The plan's uncertain parameters that the calibration fits, in order (and :data:`GRID`
when the plan says the grid is uncertain: see :func:`calibrated`)."""

GRID = ("grid_reactance_pu", "grid_damping_pu")
"""The grid's values, calibrated when ``grid.uncertain`` is true."""


def calibrated(plan) -> tuple[str, ...]:
    """The plan values the calibration fits for ``plan``: :data:`CALIBRATED`, and
    :data:`GRID` when ``grid.uncertain`` (and the bench's ``TU_pelec`` swings: with
    ``grid.tu_pelec: mechanical`` no test sees the grid), and every value the plan marks as
    a guess (``guesses``) that is one of :data:`PLAN_PARAMETERS`."""
    grid = plan.grid
    out = CALIBRATED + GRID if grid.uncertain and grid.tu_pelec == "electrical" else CALIBRATED
    by_path = {".".join(p.path): name for name, p in PLAN_PARAMETERS.items() if p.path}
    by_path["grid.reactance_pu"], by_path["grid.damping_pu"] = GRID
    more = [by_path[g] for g in plan.guesses if g in by_path and by_path[g] not in out]
    return out + tuple(dict.fromkeys(more))


def set_plan_values(plan, values: dict):
    """``plan`` with the named plan values set (validated), section by section."""
    from .base import with_values

    values = dict(values)
    if "head_loss_at_rated_flow_m" in values:  # with the surge tank's share of it
        plan = set_head_loss(plan, values.pop("head_loss_at_rated_flow_m"))
    by_section: dict[str, dict] = {}
    for name, v in values.items():
        section, key = PLAN_PARAMETERS[name].path
        by_section.setdefault(section, {})[key] = v
        if key == "water_starting_time_s":
            by_section[section]["conduits"] = None  # Tw given, not computed from conduits
    for section, changes in by_section.items():
        plan = with_values(plan, section, **changes)
    return plan


def set_head_loss(plan, loss_m: float):
    """``plan`` with the unit's head loss at rated flow ``loss_m`` [m] (at most 90 % of the
    gross head: the range is one for every plant), a surge tank's tunnel keeping its share
    of it (the tank's part moved first where it falls, so that each step is a valid plan)."""
    from .base import with_values

    loss = min(float(loss_m), 0.9 * plan.unit.gross_head_m)
    tank = plan.extensions.surge_tank
    if tank is None or plan.unit.head_loss_at_rated_flow_m <= 0:
        return with_values(plan, "unit", head_loss_at_rated_flow_m=loss)
    share = tank.tunnel_head_loss_m / plan.unit.head_loss_at_rated_flow_m
    moved = tank.model_copy(update={"tunnel_head_loss_m": share * loss})
    if loss < plan.unit.head_loss_at_rated_flow_m:
        plan = with_values(plan, "extensions", surge_tank=moved)
        return with_values(plan, "unit", head_loss_at_rated_flow_m=loss)
    plan = with_values(plan, "unit", head_loss_at_rated_flow_m=loss)
    return with_values(plan, "extensions", surge_tank=moved)
