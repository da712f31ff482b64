"""Gate-control ramp (open loop): the servomotor follows a ramp of its set point, without the
governor's correction, for the delay between the gate and the power (the water hammer)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from ..plan.schema.base import _RECORD_S, _Model
from .base import REPLAY_STROKE, Procedure


class GateRamp(_Model):
    kind: Literal["gate_ramp"]
    rate_pu_per_s: float = Field(
        ge=-10, le=10, description="Slope of the gate-control set point [pu/s]."
    )
    ramp_duration_s: float = Field(description="Duration of the ramp, then held [s].", **_RECORD_S)

    @model_validator(mode="after")
    def _check(self) -> GateRamp:
        moved = self.rate_pu_per_s * self.ramp_duration_s
        if abs(moved) > 2.0:
            raise ValueError(
                f"ramp_duration_s: {self.ramp_duration_s:g} s at {self.rate_pu_per_s:g} pu/s "
                f"moves the gate set point by {moved:g} pu; expected at most 2 pu (twice the "
                "full stroke) either way"
            )
        return self


def _pack(d) -> list[float]:
    return [d.rate_pu_per_s, d.ramp_duration_s]


def _amplitude(d) -> str:
    return f"{d.rate_pu_per_s:+g} pu/s"


def _describe(d, unit) -> str:
    return (f"Gate-control ramp of {d.rate_pu_per_s:+g} pu/s for {d.ramp_duration_s:g} s "
            f"({d.rate_pu_per_s * d.ramp_duration_s:+g} pu), without the feedback's "
            "correction")


PROCEDURE = Procedure(
    kind="gate_ramp",
    schema=GateRamp,
    words="gate-control ramp",
    label="gate ramp",
    panel="Gate ramp",
    drives="gate",
    code=5,
    pack=_pack,
    replay=REPLAY_STROKE,  # its set point is not recorded: the recorded stroke drives the water
    families=("step",),  # no droop: the governor's loop is open
    step_evidence=True,
    amplitude=_amplitude,
    describe=_describe,
)
