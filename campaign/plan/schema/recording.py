"""What the bench recorded for a test: the file and its channels."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from .base import SIGNALS, Name, _Model

ChannelUnit = Literal["pu", "MW", "Hz", "mHz", "mm", "%", "m", "m3/s", "bar", "kV", "V", "s"]


class Channel(_Model):
    """One recorded channel: its name in the file, its unit and optional linear scaling."""

    name: Name = Field(description="Channel name in the recording.")
    unit: ChannelUnit = Field("pu", description="Unit of the channel as recorded.")
    scale: float = Field(
        1.0, ge=-1e9, le=1e9, description="Multiplier applied before the unit conversion."
    )
    offset: float = Field(
        0.0, ge=-1e9, le=1e9, description="Added after scaling, before the unit conversion."
    )
    minus: Name | None = Field(
        None, description="A second channel of the recording, in the same unit, subtracted "
        "from this one before the scaling (the net head as the spiral-case pressure less the "
        "draft-tube pressure, both in bar)."
    )

    @model_validator(mode="after")
    def _check(self) -> Channel:
        if abs(self.scale) < 1e-9:
            raise ValueError(
                f"scale: {self.scale:g} makes the channel a constant; expected a multiplier "
                "other than 0 (at least 1e-9 either way)"
            )
        return self


class Recording(_Model):
    """What the bench recorded for a test."""

    file: str = Field(description="Recording file, relative to the plan's folder.")
    format: Literal["csv", "comtrade", "mat"] | None = Field(
        None, description="File format; from the extension if absent."
    )
    time_channel: str | None = Field(
        None, description="Time channel [s] (CSV column, MAT variable, `var[k]` for a matrix's "
        "row k); found by its name (time, t...) if absent, never guessed among several."
    )
    encoding: str | None = Field(
        None, description="Text encoding of the COMTRADE .cfg or the CSV (utf-8, cp1251, gbk, "
        "latin-1...); if absent, UTF-8 or the one under which the mapped channel names are found."
    )
    channels: dict[str, Channel] = Field(
        description="Model signal (freq_dev, pid_out, gate, TU_pelec...) -> recorded channel."
    )
    disturbance_time_s: float | None = Field(
        None, description="Time of the disturbance in the file [s]; found from the signal if absent."
    )
    window_start_s: float | None = Field(
        None, ge=-1e9, le=1e9, description="Where the test's record starts on the file's own "
        "time [s]: the test is the window from there for its duration_s, its disturbance "
        "start_s into it (an event of a long operating record; several tests may name "
        "windows of one file). Instead of disturbance_time_s."
    )
    averaging_s: float | None = Field(
        None, gt=0, le=3600, description="Each recorded sample is the mean over this interval "
        "before its time stamp [s] (a recorder that writes 1 s means): the model's signals are "
        "averaged the same way before they are compared with it."
    )

    @model_validator(mode="after")
    def _window(self) -> Recording:
        if self.window_start_s is not None and self.disturbance_time_s is not None:
            raise ValueError(
                "window_start_s: given with disturbance_time_s; expected one of them (the "
                "window's start puts the disturbance at window_start_s + start_s)"
            )
        return self

    @field_validator("encoding")
    @classmethod
    def _codec(cls, encoding: str | None) -> str | None:
        if encoding is None:
            return None
        import codecs

        try:
            codecs.lookup(encoding)
        except LookupError:
            raise ValueError(
                f"unknown text encoding {encoding!r}; expected a codec name such as utf-8, "
                f"cp1251, gbk, latin-1"
            ) from None
        return encoding

    @field_validator("channels")
    @classmethod
    def _known(cls, channels: dict[str, Channel]) -> dict[str, Channel]:
        for key in channels:
            if key not in SIGNALS:
                raise ValueError(
                    f"{key}: unknown signal {key!r}; expected one of {', '.join(SIGNALS)}"
                )
        return channels
