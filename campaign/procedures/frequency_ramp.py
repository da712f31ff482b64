"""Frequency ramp (open loop): the injected frequency deviation ramps, then is held."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from ..plan.schema.base import _FREQ_PU, _RECORD_S, _Model
from .base import REPLAY_FREQUENCY, Procedure


class FrequencyRamp(_Model):
    kind: Literal["frequency_ramp"]
    rate_pu_per_s: float = Field(
        ge=-0.1, le=0.1, description="Slope of the injected frequency deviation [pu/s]."
    )
    ramp_duration_s: float = Field(description="Duration of the ramp, then held [s].", **_RECORD_S)

    @model_validator(mode="after")
    def _check(self) -> FrequencyRamp:
        held = self.rate_pu_per_s * self.ramp_duration_s
        if abs(held) > _FREQ_PU["le"]:
            raise ValueError(
                f"ramp_duration_s: {self.ramp_duration_s:g} s at {self.rate_pu_per_s:g} pu/s "
                f"ends at a frequency deviation of {held:g} pu; expected at most "
                f"{_FREQ_PU['le']:g} pu either way"
            )
        return self


def _pack(d) -> list[float]:
    return [d.rate_pu_per_s, d.ramp_duration_s]


def _amplitude(d) -> str:
    return f"{d.rate_pu_per_s:+g} pu/s"


def _describe(d, unit) -> str:
    return (f"Frequency ramp of {d.rate_pu_per_s:+g} pu/s for {d.ramp_duration_s:g} s "
            f"(to {d.rate_pu_per_s * d.ramp_duration_s:+g} pu), then held")


PROCEDURE = Procedure(
    kind="frequency_ramp",
    schema=FrequencyRamp,
    words="frequency ramp",
    label="freq. ramp",
    panel="Ramp",
    drives="frequency",
    code=2,
    pack=_pack,
    replay=REPLAY_FREQUENCY,
    families=("step", "droop"),
    step_evidence=True,
    amplitude=_amplitude,
    describe=_describe,
)
