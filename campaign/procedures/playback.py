"""Play-back of an operating record (open loop): what the plant recorded drives the model.

An event of a unit in service (a loading ramp, a stop, minutes under the grid's frequency
control) has no designed disturbance: the recorded stroke drives the turbine and the water
(``target: gate``, the servomotor bypassed), or the recorded grid frequency drives the
governor of a unit on the grid (``target: frequency``), as PPMV's or PowerFactory's event
play-back and NERC MOD-026/027 validations from disturbance records do. The signal is the
test's own recording (its ``recording`` section, a window of a long file if it names one), in
a simulated run as in a bench one. No step figure is computed on it: its shape is the record's.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ..plan.schema.base import _Model
from .base import REPLAY_FREQUENCY, REPLAY_STROKE, Procedure


class Playback(_Model):
    """The test's recording drives the model: its stroke (gate) or its frequency."""

    kind: Literal["playback"]
    target: Literal["gate", "frequency"] = Field(
        description="What the record drives: the stroke (the turbine and the water follow "
        "the recorded gate) or the frequency (the recorded grid frequency into the governor)."
    )


def _drives(d) -> str:
    return d.target


def _replay(d):
    return REPLAY_STROKE if d.target == "gate" else REPLAY_FREQUENCY


def _amplitude(d) -> str:
    return f"recorded {d.target}"


def _describe(d, unit) -> str:
    what = ("the recorded stroke driving the turbine and the water" if d.target == "gate"
            else "the recorded grid frequency driving the governor")
    return f"Play-back of an operating record: {what}"


PROCEDURE = Procedure(
    kind="playback",
    schema=Playback,
    words="play-back of a record",
    label="play-back",
    panel="Play-back",
    drives=_drives,
    code=None,  # its samples are the recording's (campaign.runner.simulate_plan replays it)
    pack=None,
    replay=_replay,
    families=(),  # no step: the record's own shape
    step_evidence=False,
    amplitude=_amplitude,
    describe=_describe,
)
