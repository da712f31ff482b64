"""A test's initial condition and what disturbs it: the operating point, the disturbances
and the controller-panel values."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import (
    _CREST_PU,
    _FREQ_PU,
    _HEAD_M,
    _POWER_MW,
    _RECORD_S,
    _SIGNAL_HZ,
    Name,
    RelativePath,
    _Model,
)


class OperatingPoint(_Model):
    """Initial condition of a test: the power and/or the stroke, and the gross head."""

    power_mw: float | None = Field(None, description="Initial power P0 [MW].", **_POWER_MW)
    stroke_pct: float | None = Field(
        None, ge=0, le=100, description="Initial servomotor stroke [%] (as stated in the plan)."
    )
    gross_head_m: float | None = Field(
        None, description="Gross head during the test [m]; the unit's if absent.", **_HEAD_M
    )

    @model_validator(mode="after")
    def _check(self) -> OperatingPoint:
        if self.power_mw is None and self.stroke_pct is None:
            raise ValueError("got neither power_mw nor stroke_pct; expected power_mw [MW] "
                             "and/or stroke_pct [%]")
        return self


class FrequencyStep(_Model):
    kind: Literal["frequency_step"]
    amplitude_pu: float = Field(description="Step of injected frequency deviation [pu].", **_FREQ_PU)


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


class Sinus(_Model):
    kind: Literal["sinus"]
    frequency_hz: float = Field(description="Frequency of the sinus [Hz].", **_SIGNAL_HZ)
    crest_pu: float = Field(description="Crest amplitude [pu frequency].", **_CREST_PU)
    sinus_duration_s: float | None = Field(
        None, description="How long the sinus lasts [s]; to the end of the record if absent.",
        **_RECORD_S,
    )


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


class LoadStep(_Model):
    kind: Literal["load_step"]
    amplitude_pu: float = Field(
        ge=-1, le=1, description="Load step [pu of rated turbine power]."
    )


class SignalFile(_Model):
    """A disturbance signal read from a file (CSV with a time column and a value column)."""

    kind: Literal["file"]
    target: Literal["frequency", "load", "gate"] = Field(
        description="What the signal drives: injected frequency, island load or gate set point."
    )
    path: RelativePath = Field(description="CSV file, relative to the plan's folder.")
    time_column: Name = Field("time_s", description="Time column [s], from the disturbance.")
    value_column: Name = Field(description="Value column [pu].")


Disturbance = Annotated[
    FrequencyStep | FrequencyRamp | FrequencySweep | Sinus | GateRamp | LoadStep | SignalFile,
    Field(discriminator="kind"),
]
OPEN_LOOP_KINDS = {"frequency_step", "frequency_ramp", "frequency_sweep", "sinus", "gate_ramp"}
CLOSED_LOOP_KINDS = {"load_step"}


class Panel(_Model):
    """Controller-panel values of the bench (section 6.1)."""

    delta_p0_mw: float = Field(
        0.0, ge=-1500, le=1500, description="Delta P0: change of load reference [MW]."
    )
    delta_f0_pu: float = Field(0.0, description="Delta F0: frequency offset [pu].", **_FREQ_PU)
