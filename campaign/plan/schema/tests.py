"""The numbered tests with their anticipated results, and the steady-state monitoring."""

from __future__ import annotations

import difflib
import math
from typing import Annotated, Literal

from pydantic import Field, model_validator

from ...analysis.scope import AT_FREQUENCY, METRIC_SCOPE
from ...procedures.registry import BY_KIND, families
from .base import (
    _FIGURE,
    _HEAD_M,
    _POWER_MW,
    _RECORD_S,
    MAX_RECORD_S,
    MAX_SAMPLES,
    MAX_STEPS,
    MIN_SAMPLES_AFTER,
    MIN_SAMPLES_BEFORE,
    MIN_SINUS_PERIODS,
    SIGNALS,
    Feedback,
    Label,
    Name,
    Prose,
    _Model,
)
from .disturbances import CLOSED_LOOP_KINDS, OPEN_LOOP_KINDS, Disturbance, OperatingPoint, Panel
from .equipment import GovernorOverride
from .recording import Recording

METRICS = tuple(METRIC_SCOPE)
"""The metrics an anticipated result can check (:data:`campaign.analysis.results.METRICS`)."""

_FAMILY_TESTS = {
    "any": "any test",
    "step": "step, ramp, load-step and file tests",
    "droop": "step, frequency-ramp, load-step and file tests",
    "closed_loop": "closed-loop tests",
    "sweep": "frequency-sweep tests",
    "sinus": "sinus tests",
}


class Expectation(_Model):
    """An anticipated result: a checkable figure, or free text carried to the report.

    A checkable one names a metric computed on one signal and gives either ``expected`` with a
    ``tolerance``, or bounds ``min`` and/or ``max``.
    """

    text: Prose | None = Field(None, description="The anticipated result in words.")
    metric: Label | None = Field(
        None, description="Name of the figure computed on the run (`campaign.analysis."
        "results.METRICS`)."
    )
    signal: Label | None = Field(None, description="Signal the metric is computed on.")
    expected: float | None = Field(
        None, description="Expected value, in the metric's unit.", **_FIGURE
    )
    tolerance: float | None = Field(
        None, ge=0, le=1e6, description="Accepted |actual - expected|."
    )
    min: float | None = Field(None, description="Lowest accepted value.", **_FIGURE)
    max: float | None = Field(None, description="Highest accepted value.", **_FIGURE)
    frequency_hz: float | None = Field(
        None, gt=0, le=1e4, description="Frequency a sweep's gain or phase is read at [Hz] "
        "(sweep_gain, sweep_phase_deg only)."
    )

    @model_validator(mode="after")
    def _check(self) -> Expectation:
        if self.metric is None:
            if self.text is None:
                raise ValueError("got neither metric nor text; expected a metric to check or a text")
            if any(v is not None for v in (self.expected, self.tolerance, self.min, self.max)):
                raise ValueError("metric: missing; expected, tolerance, min and max need a metric")
            if self.signal is not None or self.frequency_hz is not None:
                raise ValueError("metric: missing; a signal or a frequency_hz needs a metric "
                                 "computed on it")
            return self
        if self.metric not in METRIC_SCOPE:
            near = difflib.get_close_matches(self.metric, METRICS, n=1, cutoff=0.6)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ValueError(
                f"metric: unknown metric {self.metric!r}{hint}; expected one of "
                f"{', '.join(METRICS)}"
            )
        if self.signal is not None and self.signal not in SIGNALS:
            near = difflib.get_close_matches(self.signal, SIGNALS, n=1, cutoff=0.6)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ValueError(
                f"signal: unknown signal {self.signal!r}{hint}; expected one of {', '.join(SIGNALS)}"
            )
        _, signals, needs_signal = METRIC_SCOPE[self.metric]
        if signals is not None and self.signal is not None and self.signal not in signals:
            raise ValueError(
                f"signal: {self.metric} is not computed on {self.signal}; expected one of "
                f"{', '.join(signals)}"
            )
        if needs_signal and self.signal is None:
            on = ", ".join(signals or SIGNALS)
            raise ValueError(
                f"signal: missing; expected the signal {self.metric} is computed on: one of {on}"
            )
        if self.metric in AT_FREQUENCY and self.frequency_hz is None:
            raise ValueError(
                f"frequency_hz: missing; expected the frequency {self.metric} is read at [Hz]"
            )
        if self.metric not in AT_FREQUENCY and self.frequency_hz is not None:
            raise ValueError(
                f"frequency_hz: {self.metric} is not read at a frequency; expected "
                f"frequency_hz only with {' or '.join(sorted(AT_FREQUENCY))}"
            )
        if self.expected is None and self.min is None and self.max is None:
            raise ValueError(
                f"metric {self.metric!r} has nothing to check; expected 'expected' (with "
                "'tolerance') or 'min'/'max'"
            )
        if self.expected is not None and self.tolerance is None:
            raise ValueError("tolerance: missing; expected a tolerance with 'expected'")
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(
                f"min: {self.min:g} is above max ({self.max:g}); expected min <= max"
            )
        return self


class Test(_Model):
    """One numbered test (section 6)."""

    number: int = Field(ge=1, le=9999, description="Test number (#N).")
    title: Name = Field(description="Short description.")
    mode: Literal["open_loop", "closed_loop"] = Field(description="Open loop or closed loop.")
    feedback: Feedback | None = Field(
        None, description="Droop feedback for this test; the governor's if absent."
    )
    operating_point: OperatingPoint
    disturbance: Disturbance
    start_s: float = Field(
        10.0, ge=0, le=MAX_RECORD_S, description="Disturbance start in the record [s]."
    )
    duration_s: float = Field(description="Record length [s].", **_RECORD_S)
    pss: bool = Field(False, description="PSS emulation on (closed loop only).")
    panel: Panel = Field(default_factory=Panel)
    governor: GovernorOverride | None = Field(None, description="Settings changed for this test.")
    anticipated: list[Expectation] = Field(default_factory=list, max_length=100)
    recording: Recording | None = None
    day: int | None = Field(None, ge=1, le=366, description="Test day; planned in order if absent.")
    setup_min: float = Field(
        15.0, ge=0, le=1440, description="Set-up time before the test [min]."
    )
    filter_order: int = Field(5, ge=1, le=10, description="Order of the Butterworth low-pass "
                              "of the figures and slow comparisons (the methodology's 5).")
    filter_cutoff_hz: float = Field(0.5, ge=0.001, le=5000, description="Cut-off of that filter "
                                    "[Hz] (the methodology's 0.5 Hz), below the record's "
                                    "Nyquist frequency.")

    @model_validator(mode="after")
    def _check(self) -> Test:
        kind = self.disturbance.kind
        if self.mode == "open_loop" and kind in CLOSED_LOOP_KINDS:
            raise ValueError(
                f"disturbance.kind: {kind!r} is a closed-loop disturbance but the test's mode is "
                f"open_loop; expected mode closed_loop, or one of {', '.join(sorted(OPEN_LOOP_KINDS))}"
            )
        if self.mode == "closed_loop" and kind in OPEN_LOOP_KINDS:
            raise ValueError(
                f"disturbance.kind: {kind!r} is an open-loop disturbance but the test's mode is "
                f"closed_loop; expected mode open_loop, or one of {', '.join(sorted(CLOSED_LOOP_KINDS))}"
            )
        if BY_KIND[kind].mode is None:  # a file's, a play-back's: the mode of what it drives
            want = BY_KIND[kind].drive(self.disturbance).mode
            if self.mode != want:
                raise ValueError(
                    f"disturbance.target: a {BY_KIND[kind].words} driving "
                    f"{self.disturbance.target} needs mode {want} (the test's mode is "
                    f"{self.mode}); expected mode {want}"
                )
        if kind == "playback":
            signal = BY_KIND[kind].replayed_by(self.disturbance).signal
            if self.recording is None:
                raise ValueError(
                    "recording: missing; a play-back is driven by the test's recording "
                    f"(expected a recording that maps {signal})"
                )
            if signal not in self.recording.channels:
                raise ValueError(
                    f"recording.channels: {signal} is not mapped; a play-back of the "
                    f"{self.disturbance.target} is driven by the recorded {signal} (expected "
                    f"{signal} among the channels, with {', '.join(self.recording.channels)})"
                )
        if self.pss and self.mode != "closed_loop":
            raise ValueError(
                "pss: the PSS emulation needs mode closed_loop (the test's mode is open_loop); "
                "expected pss: false in open loop"
            )
        if self.start_s >= self.duration_s:
            raise ValueError(
                f"start_s: {self.start_s:g} s is not before duration_s ({self.duration_s:g} s); "
                "expected the disturbance to start within the record"
            )
        have = families(kind, self.mode)
        for i, e in enumerate(self.anticipated):
            if e.metric is None:
                continue
            family = METRIC_SCOPE[e.metric][0]
            if family not in have:
                fits = [m for m in METRICS if METRIC_SCOPE[m][0] in have]
                raise ValueError(
                    f"anticipated[{i}].metric: {e.metric} is computed on "
                    f"{_FAMILY_TESTS[family]} only, and test #{self.number} is a {self.mode} "
                    f"{kind} test; expected one of {', '.join(fits)}"
                )
        return self

    def record_problem(self, sample_rate_hz: float, step_s: float) -> tuple[str, str] | None:
        """What the analysis of this test cannot do at a record's sample rate and step.

        Returns ``(key, message)`` or None: the record holds the samples the analysis needs
        around the disturbance, the filter's cut-off and the injected frequencies are below
        the Nyquist frequency, and the simulation's size stays within bounds.
        """
        fs, nyquist = sample_rate_hz, sample_rate_hz / 2
        rate = f"simulation.sample_rate_hz {fs:g} Hz"
        steps = self.duration_s / step_s
        if steps > MAX_STEPS:
            return "duration_s", (
                f"{self.duration_s:g} s at simulation.step_s {step_s:g} s is {steps:.4g} steps; "
                f"expected at most {MAX_STEPS:,} steps (a shorter record or a larger step_s)"
            )
        n = math.floor(self.duration_s * fs + 1e-9) + 1  # as the simulator and the bench import
        if n > MAX_SAMPLES:
            return "duration_s", (
                f"{self.duration_s:g} s at {rate} is {n:,} samples; expected at most "
                f"{MAX_SAMPLES:,} samples (a shorter record or a lower sample rate)"
            )
        before = min(max(math.ceil(self.start_s * fs - 1e-9), 0), n)  # samples at t < start_s
        after = n - before
        if before < MIN_SAMPLES_BEFORE:
            return "start_s", (
                f"the disturbance at {self.start_s:g} s leaves {before} sample(s) before it at "
                f"{rate}; expected at least {MIN_SAMPLES_BEFORE} samples before the disturbance "
                f"(start_s >= {MIN_SAMPLES_BEFORE / fs:g} s): the analysis measures every change "
                "from the level before it"
            )
        if after < MIN_SAMPLES_AFTER:
            return "duration_s", (
                f"a {self.duration_s:g} s record at {rate} holds {after} sample(s) from the "
                f"disturbance at {self.start_s:g} s on; expected at least {MIN_SAMPLES_AFTER} "
                f"(duration_s >= {(before + MIN_SAMPLES_AFTER - 1) / fs:.6g} s)"
            )
        if not self.filter_cutoff_hz < nyquist:
            return "filter_cutoff_hz", (
                f"{self.filter_cutoff_hz:g} Hz is not below the record's Nyquist frequency "
                f"({rate} -> fs/2 = {nyquist:g} Hz); expected 0 < filter_cutoff_hz < fs/2"
            )
        d = self.disturbance
        if d.kind == "frequency_sweep" and not d.end_hz < nyquist:
            return "disturbance.end_hz", (
                f"the sweep ends at {d.end_hz:g} Hz, not below the record's Nyquist frequency "
                f"({rate} -> fs/2 = {nyquist:g} Hz); expected end_hz < fs/2"
            )
        if d.kind == "sinus":
            if not d.frequency_hz < nyquist:
                return "disturbance.frequency_hz", (
                    f"{d.frequency_hz:g} Hz is not below the record's Nyquist frequency ({rate} "
                    f"-> fs/2 = {nyquist:g} Hz); expected frequency_hz < fs/2"
                )
            need_s = MIN_SINUS_PERIODS / d.frequency_hz
            lasts = self.duration_s - self.start_s
            if d.sinus_duration_s is not None and d.sinus_duration_s < lasts:
                lasts, key = d.sinus_duration_s, "disturbance.sinus_duration_s"
            else:
                key = "duration_s"
            if lasts < need_s - 1e-9:
                return key, (
                    f"the sinus at {d.frequency_hz:g} Hz lasts {lasts:g} s in the record; "
                    f"expected at least {MIN_SINUS_PERIODS} periods ({need_s:g} s): the analysis "
                    "fits whole cycles after the first"
                )
        return None


class SteadyState(_Model):
    """Steady-state monitoring (section 6.2): the operating points to visit."""

    strokes_pct: list[Annotated[float, Field(ge=0, le=100)]] = Field(
        default_factory=list, max_length=1000, description="Strokes to visit [%]."
    )
    powers_mw: list[Annotated[float, Field(**_POWER_MW)]] = Field(
        default_factory=list, max_length=1000, description="Powers to visit [MW]."
    )
    gross_head_m: float | None = Field(
        None, description="Gross head; the unit's if absent.", **_HEAD_M
    )
