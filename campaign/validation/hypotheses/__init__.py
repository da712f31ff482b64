"""The library of hypotheses: what can make the plan's model differ from the unit.

One file each (see :mod:`.base` for what a hypothesis declares), listed here. Each is a model
extension switched on or a plan value refitted, with physically meaningful parameters (units
in their names, bounds from physics), the signature it leaves in the residuals, the tests
that identify it and its evidence. ``apply(plan, values)`` returns the plan with the cause in
it, validated as a loaded plan is.
"""

from __future__ import annotations

from . import (
    backlash,
    closing_rate_limit,
    elastic_water_column,
    frequency_dead_band,
    frequency_measurement_delay,
    grid_connection,
    head_loss,
    opening_rate_limit,
    pid_structure,
    power_transducer_lag,
    servo_dead_time,
    surge_tank,
    tailwater_rise,
    turbine_characteristic,
    water_starting_time,
)
from .base import Hypothesis, Parameter
from .parameters import CALIBRATED, PLAN_PARAMETERS, calibrated, set_plan_values

LIBRARY: tuple[Hypothesis, ...] = (
    servo_dead_time.HYPOTHESIS,
    opening_rate_limit.HYPOTHESIS,
    closing_rate_limit.HYPOTHESIS,
    backlash.HYPOTHESIS,
    frequency_dead_band.HYPOTHESIS,
    water_starting_time.HYPOTHESIS,
    elastic_water_column.HYPOTHESIS,
    surge_tank.HYPOTHESIS,
    head_loss.HYPOTHESIS,
    tailwater_rise.HYPOTHESIS,
    power_transducer_lag.HYPOTHESIS,
    turbine_characteristic.HYPOTHESIS,
    frequency_measurement_delay.HYPOTHESIS,
    pid_structure.HYPOTHESIS,
    grid_connection.HYPOTHESIS,
)
"""Every hypothesis the diagnosis tries, in order."""

BY_NAME = {h.name: h for h in LIBRARY}


def apply_all(plan, fitted: dict[str, dict], library=LIBRARY):
    """The plan with every fitted hypothesis switched on (name -> parameter values)."""
    by_name = {h.name: h for h in library}
    for name, values in fitted.items():
        plan = by_name[name].apply(plan, values)
    return plan


__all__ = ["Hypothesis", "Parameter", "LIBRARY", "BY_NAME", "apply_all", "PLAN_PARAMETERS",
           "CALIBRATED", "calibrated", "set_plan_values"]
