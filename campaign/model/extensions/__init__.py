"""The registry of model extensions: one file each, listed here in the loop's order.

To add an extension, write its file (see :mod:`.base` for what it declares and
:mod:`.backlash` for a short one) and add one line below. The plan's ``extensions`` section,
the simulator's packed layout and compiled loop, the plan docs, the report's settings table
and the generic tests follow from this list.
"""

from __future__ import annotations

from . import (
    backlash,
    elastic_water_column,
    frequency_measurement_delay,
    frequency_transducer_lag,
    power_transducer_lag,
    servo_dead_time,
    surge_tank,
    tailwater_rise,
)
from .base import IGNORED, POINTS, Extension, Packing

REGISTRY: tuple[Extension, ...] = (
    servo_dead_time.EXTENSION,
    backlash.EXTENSION,
    elastic_water_column.EXTENSION,
    surge_tank.EXTENSION,
    tailwater_rise.EXTENSION,
    power_transducer_lag.EXTENSION,
    frequency_transducer_lag.EXTENSION,
    frequency_measurement_delay.EXTENSION,
)
"""Every model extension, in the plan's order; within a point of the loop, in this order."""

BY_KEY = {e.key: e for e in REGISTRY}

__all__ = ["REGISTRY", "BY_KEY", "Extension", "Packing", "POINTS", "IGNORED"]
