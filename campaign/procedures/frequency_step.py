"""Frequency step (open loop): a step of the injected frequency deviation (the methodology's
Test #1, section 6.3)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ..plan.schema.base import _FREQ_PU, _Model
from .base import REPLAY_FREQUENCY, Procedure


class FrequencyStep(_Model):
    kind: Literal["frequency_step"]
    amplitude_pu: float = Field(description="Step of injected frequency deviation [pu].", **_FREQ_PU)


def _pack(d) -> list[float]:
    return [d.amplitude_pu]


def _amplitude(d) -> str:
    return f"{d.amplitude_pu:+g} pu"


def _describe(d, unit) -> str:
    sign = "Negative" if d.amplitude_pu < 0 else "Positive"
    return (f"{sign} frequency step of {d.amplitude_pu:+g} pu "
            f"({d.amplitude_pu * unit.rated_frequency_hz * 1000:+.0f} mHz)")


PROCEDURE = Procedure(
    kind="frequency_step",
    schema=FrequencyStep,
    words="frequency step",
    label="freq. step",
    panel="Step",
    drives="frequency",
    code=1,
    pack=_pack,
    replay=REPLAY_FREQUENCY,
    families=("step", "droop"),
    step_evidence=True,
    amplitude=_amplitude,
    describe=_describe,
)
