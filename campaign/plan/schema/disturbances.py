"""A test's initial condition and what disturbs it: the operating point, the disturbances
and the controller-panel values.

Each kind of disturbance is declared by its procedure (:mod:`campaign.procedures`, one file
each): its section is taken from there, and the union of them all from its registry.
"""

from __future__ import annotations

import operator
from functools import reduce
from typing import Annotated

from pydantic import Field, model_validator

from ...procedures.file import SignalFile
from ...procedures.frequency_ramp import FrequencyRamp
from ...procedures.frequency_step import FrequencyStep
from ...procedures.frequency_sweep import FrequencySweep
from ...procedures.gate_ramp import GateRamp
from ...procedures.load_step import LoadStep
from ...procedures.registry import CLOSED_LOOP_KINDS, OPEN_LOOP_KINDS, PROCEDURES
from ...procedures.sinus import Sinus
from .base import _FREQ_PU, _HEAD_M, _POWER_MW, _Model


class OperatingPoint(_Model):
    """Initial condition of a test: the power and/or the stroke, and the gross head."""

    power_mw: float | None = Field(None, description="Initial power P0 [MW].", **_POWER_MW)
    stroke_pct: float | None = Field(
        None, ge=0, le=100, description="Initial servomotor stroke [%] (as stated in the plan)."
    )
    gross_head_m: float | None = Field(
        None, description="Gross head during the test [m]; the unit's if absent.", **_HEAD_M
    )

    @model_validator(mode="after")
    def _check(self) -> OperatingPoint:
        if self.power_mw is None and self.stroke_pct is None:
            raise ValueError("got neither power_mw nor stroke_pct; expected power_mw [MW] "
                             "and/or stroke_pct [%]")
        return self


Disturbance = Annotated[reduce(operator.or_, (p.schema for p in PROCEDURES)),
                        Field(discriminator="kind")]
"""One of the procedures' sections (:mod:`campaign.procedures`), told apart by ``kind``."""

__all__ = ["OperatingPoint", "FrequencyStep", "FrequencyRamp", "FrequencySweep", "Sinus",
           "GateRamp", "LoadStep", "SignalFile", "Disturbance", "OPEN_LOOP_KINDS",
           "CLOSED_LOOP_KINDS", "Panel"]


class Panel(_Model):
    """Controller-panel values of the bench (section 6.1)."""

    delta_p0_mw: float = Field(
        0.0, ge=-1500, le=1500, description="Delta P0: change of load reference [MW]."
    )
    delta_f0_pu: float = Field(0.0, description="Delta F0: frequency offset [pu].", **_FREQ_PU)
