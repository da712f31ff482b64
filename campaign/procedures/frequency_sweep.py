"""Frequency sweep (open loop): a sinus of the injected frequency deviation whose frequency
sweeps from 0.01 to 5 Hz, for the governor's and the unit's frequency response (the
methodology's Test #2, section 6.3)."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from ..plan.schema.base import _CREST_PU, _RECORD_S, _SIGNAL_HZ, _Model
from .base import REPLAY_FREQUENCY, Procedure


class FrequencySweep(_Model):
    kind: Literal["frequency_sweep"]
    start_hz: float = Field(0.01, description="Start frequency [Hz].", **_SIGNAL_HZ)
    end_hz: float = Field(5.0, description="End frequency [Hz].", **_SIGNAL_HZ)
    crest_pu: float = Field(description="Crest amplitude [pu frequency].", **_CREST_PU)
    sweep_duration_s: float = Field(description="Duration of the sweep [s].", **_RECORD_S)
    law: Literal["logarithmic", "linear"] = Field("logarithmic", description="Sweep law.")

    @model_validator(mode="after")
    def _check(self) -> FrequencySweep:
        if self.end_hz <= self.start_hz:
            raise ValueError(
                f"end_hz: {self.end_hz:g} Hz is not above start_hz ({self.start_hz:g} Hz); "
                "expected start_hz < end_hz"
            )
        return self


def _pack(d) -> list[float]:
    return [d.crest_pu, d.sweep_duration_s, d.start_hz, d.end_hz,
            0.0 if d.law == "logarithmic" else 1.0, math.log(d.end_hz / d.start_hz)]


def _amplitude(d) -> str:
    return f"±{d.crest_pu:g} pu"


def _describe(d, unit) -> str:
    return (f"Frequency sweep ({d.law}) from {d.start_hz:g} Hz to {d.end_hz:g} Hz over "
            f"{d.sweep_duration_s:g} s, crest amplitude {d.crest_pu:g} pu")


PROCEDURE = Procedure(
    kind="frequency_sweep",
    schema=FrequencySweep,
    words="frequency sweep",
    label="freq. sweep",
    panel="Sweep",
    drives="frequency",
    code=3,
    pack=_pack,
    replay=REPLAY_FREQUENCY,
    families=("sweep",),
    step_evidence=False,
    amplitude=_amplitude,
    describe=_describe,
    figures=("injected", "bode"),
)
