"""A signal from a file: a recorded or computed disturbance that drives the injected
frequency, the gate set point or the island load (the file's ``target``)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ..plan.schema.base import Name, RelativePath, _Model
from .base import REPLAY_FREQUENCY, REPLAY_LOAD, REPLAY_STROKE, Procedure


class SignalFile(_Model):
    """A disturbance signal read from a file (CSV with a time column and a value column)."""

    kind: Literal["file"]
    target: Literal["frequency", "load", "gate"] = Field(
        description="What the signal drives: injected frequency, island load or gate set point."
    )
    path: RelativePath = Field(description="CSV file, relative to the plan's folder.")
    time_column: Name = Field("time_s", description="Time column [s], from the disturbance.")
    value_column: Name = Field(description="Value column [pu].")


def _drives(d) -> str:
    return d.target


def _replay(d):
    # what the file drives, as recorded: the island's load, the injected frequency, or the
    # stroke itself (a gate set point is not recorded; the recorded stroke drives the water
    # and the turbine, as a gate ramp's does)
    return {"load": REPLAY_LOAD, "frequency": REPLAY_FREQUENCY, "gate": REPLAY_STROKE}[d.target]


def _amplitude(d) -> str:
    return f"{d.target}: {d.value_column}"


def _describe(d, unit) -> str:
    return f"Signal {d.value_column!r} of {d.path} driving the {d.target}"


PROCEDURE = Procedure(
    kind="file",
    schema=SignalFile,
    words="signal from a file",
    label="from file",
    panel="File",
    drives=_drives,
    code=None,  # its samples come with the simulation (campaign.runner.read_signal_file)
    pack=None,
    replay=_replay,
    # analysed as a step (its levels before and after), but not read by the hypotheses as a
    # step's evidence: its shape is the file's
    families=("step", "droop"),
    step_evidence=False,
    amplitude=_amplitude,
    describe=_describe,
)
