"""What every section of the plan shares: the signals, the limits a later command needs,
the shared bounds, the strict base model and the checked texts.

It imports nothing of the plan's other sections, nor of the analysis: the procedures
(:mod:`campaign.procedures`) build their sections on it."""

from __future__ import annotations

import datetime as _dt
import re
from pathlib import PurePosixPath, PureWindowsPath
from typing import Annotated, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, StringConstraints

from ...signals import NAMES

SIGNALS = NAMES
"""The simulator's and the bench's signals, by their bench names (units: pu; the table of
:mod:`campaign.signals`)."""

Feedback = Literal["gate", "pid_output", "power"]
PositiveFloat = Annotated[float, Field(gt=0)]
NonNegativeFloat = Annotated[float, Field(ge=0)]

# ----------------------------------------------------------------- limits a later command needs

MAX_RECORD_S = 10_800.0
"""Longest record, ramp, sweep or sinus [s] (3 h)."""
MAX_STEPS = 20_000_000
"""Most integration steps in one test (``duration_s / simulation.step_s``): a few seconds of
the compiled loop."""
MAX_SAMPLES = 2_000_000
"""Most samples in one test's record (``duration_s x simulation.sample_rate_hz``): the trace
of eleven signals stays under 200 MB."""
MIN_SAMPLES_BEFORE = 3
"""Samples the record needs before the disturbance: the analysis measures every change from
the level (and the noise) before it."""
MIN_SAMPLES_AFTER = 3
"""Samples the record needs from the disturbance on."""
MIN_SINUS_PERIODS = 2
"""Periods of a sinus the record needs after its start: the analysis fits whole cycles after
the first (the transient)."""
HEAD_RATIO = (0.2, 2.0)
"""Gross heads the model takes, as a fraction of the rated net head."""
POWER_CHECK = (0.5, 2.0)
"""Accepted ratio of the rated turbine power to rho g Qr Hr eta (a unit's error is 1000x)."""
DATES = (_dt.date(1950, 1, 1), _dt.date(2199, 12, 31))
"""Campaign dates the planning printout can lay out."""

# shared bounds, declared once (a governor's setting and its per-test override)
_GAIN = {"ge": 0, "le": 100}
_FILTER_S = {"gt": 0, "le": 10}  # a filter's time constant that divides
_LAG_S = {"ge": 0, "le": 60}  # a lag that may be absent (0)
_DROOP = {"ge": 0, "le": 1}
_DEAD_BAND = {"ge": 0, "le": 0.1}
_FREQ_PU = {"ge": -0.2, "le": 0.2}  # an injected or offset frequency deviation [pu]
_CREST_PU = {"gt": 0, "le": 0.2}
_RECORD_S = {"gt": 0, "le": MAX_RECORD_S}
_SIGNAL_HZ = {"gt": 0, "le": 1000}
_HEAD_M = {"ge": 1, "le": 2000}
_POWER_MW = {"ge": 0, "le": 1500}
_FIGURE = {"ge": -1e6, "le": 1e6}  # a metric's value, in its unit (pu, s, Hz, %, deg)


class _Model(BaseModel):
    # strict: a boolean is not a number, a text is not a number, a number is not a text
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, strict=True)


# --------------------------------------------------------------------------- texts

_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f\ud800-\udfff\u2028\u2029]")
_CONTROL_OR_BREAK = re.compile(r"[\x00-\x1f\x7f-\x9f\ud800-\udfff\u2028\u2029]")


def _printable(value: str, multiline: bool = False) -> str:
    bad = (_CONTROL if multiline else _CONTROL_OR_BREAK).search(value)
    if bad:
        what = "a line break" if bad[0] in "\n\r\u2028\u2029" else "a control character"
        raise ValueError(
            f"got a text with {what} (U+{ord(bad[0]):04X}) at character {bad.start() + 1}; "
            f"expected printable text{'' if multiline else ' on one line'}"
        )
    return value


def _one_line(value: str) -> str:
    return _printable(value)


def _filled(value: str) -> str:
    _printable(value)
    if not value.strip():
        raise ValueError(f"got an empty text ({value!r}); expected a name")
    return value


def _relative_path(value: str) -> str:
    _filled(value)
    posix, windows = PurePosixPath(value), PureWindowsPath(value)
    if posix.is_absolute() or windows.is_absolute() or windows.drive or value.startswith("~"):
        raise ValueError(
            f"got the absolute path {value!r}; expected a file relative to the plan's folder"
        )
    if ".." in posix.parts or ".." in windows.parts:
        raise ValueError(
            f"got {value!r}, which leaves the plan's folder; expected a file in the plan's "
            "folder or below it"
        )
    return value


Name = Annotated[str, StringConstraints(max_length=200), AfterValidator(_filled)]
"""A required name or title: printable, one line, not empty."""
Label = Annotated[str, StringConstraints(max_length=200), AfterValidator(_one_line)]
"""An optional label: printable, one line, may be empty."""
Prose = Annotated[str, StringConstraints(max_length=2000),
                  AfterValidator(lambda v: _printable(v, multiline=True))]
"""Free text: printable, may hold line breaks."""
RelativePath = Annotated[str, StringConstraints(max_length=1000), AfterValidator(_relative_path)]
"""A file relative to the plan's folder, never outside it."""
