"""Load step (closed loop): a step of the bench island's load, the unit governing the island's
frequency (the methodology's Test #4, section 6.4), with or without the PSS emulation (Tests
#5 and #6, section 6.5)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ..plan.schema.base import _Model
from .base import REPLAY_LOAD, Procedure


class LoadStep(_Model):
    kind: Literal["load_step"]
    amplitude_pu: float = Field(
        ge=-1, le=1, description="Load step [pu of rated turbine power]."
    )


def _pack(d) -> list[float]:
    return [d.amplitude_pu]


def _amplitude(d) -> str:
    return f"{d.amplitude_pu:+g} pu"


def _describe(d, unit) -> str:
    return (f"Load step of {d.amplitude_pu:+g} pu "
            f"({d.amplitude_pu * unit.rated_turbine_power_mw:+.2f} MW)")


PROCEDURE = Procedure(
    kind="load_step",
    schema=LoadStep,
    words="load step",
    label="load step",
    panel="Step",
    drives="load",
    code=6,
    pack=_pack,
    replay=REPLAY_LOAD,  # not with the PSS: the recorded load carries its modulation
    families=("step", "droop"),
    step_evidence=True,
    amplitude=_amplitude,
    describe=_describe,
)
