"""Model extensions, all off by default: the section is derived from the extension registry.

Each key and its type, bounds and description come from one file of
:mod:`campaign.model.extensions`; its cross-section check (with the unit's data) runs in
:meth:`campaign.plan.schema.Plan._check` through :func:`check_extensions`.
"""

from __future__ import annotations

from pydantic import create_model

from ...model.extensions import REGISTRY
from ...model.extensions.elastic_water_column import ElasticWaterColumn
from ...model.extensions.surge_tank import SurgeTank
from ...model.extensions.tailwater_rise import TailwaterRise
from .base import _Model

Extensions = create_model(
    "Extensions",
    __base__=_Model,
    __doc__="Model extensions, all off by default. Off, each is exactly the baseline model.",
    __module__=__name__,
    **{ext.key: (ext.annotation, ext.field) for ext in REGISTRY},
)


def check_extensions(plan) -> str | None:
    """The first failing cross-section check of the plan's extensions, or None."""
    for ext in REGISTRY:
        if ext.check is not None:
            problem = ext.check(getattr(plan.extensions, ext.key), plan)
            if problem:
                return problem
    return None


__all__ = ["Extensions", "ElasticWaterColumn", "SurgeTank", "TailwaterRise", "check_extensions"]
