"""An elastic water column: the penstock's pressure waves."""

from __future__ import annotations

from ...model.extensions.elastic_water_column import ElasticWaterColumn, finest_segments
from .base import Hypothesis, Parameter, with_extension


def _start(plan):
    return 0.25


def apply(plan, v):
    """The column of travel time ``te`` in ``plan``, in at least 6 segments (a short
    penstock's sub-stepped: :func:`~campaign.model.extensions.elastic_water_column.substeps`)."""
    te = v["wave_travel_time_s"]
    segments = finest_segments(te, plan.simulation.step_s)
    return with_extension(plan, "elastic_water_column",
                          ElasticWaterColumn(wave_travel_time_s=float(te), segments=segments))


HYPOTHESIS = Hypothesis(
    "elastic_water_column",
    # a minimum of the misfit where each of the model's modes meets one of the plant's: a
    # grid of 32 points, 11 % apart (a valley is about 12 % wide), up to 1.5 s so that a 1 s
    # penstock is not at the range's edge
    (Parameter("wave_travel_time_s", 0.05, 1.5, _start, "wave travel time L/a",
               grid_points=32),),
    apply,
    "a resonance of power and head at 1/(4 Te) that the rigid column does not have",
    "the frequency sweep above 0.3 Hz (Test #2)",
)
