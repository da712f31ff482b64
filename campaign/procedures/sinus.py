"""Sinus (open loop): a sinus of the injected frequency deviation at one frequency (the
methodology's 0.05 Hz), for the gains and phases of the governor's chain (Test #3, section
6.3)."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field

from ..plan.schema.base import _CREST_PU, _RECORD_S, _SIGNAL_HZ, _Model
from .base import REPLAY_FREQUENCY, Procedure


class Sinus(_Model):
    kind: Literal["sinus"]
    frequency_hz: float = Field(description="Frequency of the sinus [Hz].", **_SIGNAL_HZ)
    crest_pu: float = Field(description="Crest amplitude [pu frequency].", **_CREST_PU)
    sinus_duration_s: float | None = Field(
        None, description="How long the sinus lasts [s]; to the end of the record if absent.",
        **_RECORD_S,
    )


def _pack(d) -> list[float]:
    dur = d.sinus_duration_s
    return [d.crest_pu, d.frequency_hz, math.inf if dur is None else dur]


def _amplitude(d) -> str:
    return f"±{d.crest_pu:g} pu"


def _describe(d, unit) -> str:
    tail = f" for {d.sinus_duration_s:g} s" if d.sinus_duration_s else ""
    return f"{d.frequency_hz:g} Hz frequency sinus, crest amplitude {d.crest_pu:g} pu{tail}"


PROCEDURE = Procedure(
    kind="sinus",
    schema=Sinus,
    words="frequency sinus",
    label="freq. sinus",
    panel="Sinus",
    drives="frequency",
    code=4,
    pack=_pack,
    replay=REPLAY_FREQUENCY,
    families=("sinus",),
    step_evidence=False,
    amplitude=_amplitude,
    describe=_describe,
    figures=("injected", "pid_gate", "power_estimate"),
)
