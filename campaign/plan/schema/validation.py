"""How ``campaign validate`` judges the plan's model: the tolerances and the search's settings.

The windows and the error measures are those of IEC 61400-27-2 (mean error, mean absolute
error and maximum error in the pre-disturbance, transient and steady-state windows, each a
share of the measured change). That standard defines how the errors are computed, not how
large they may be: acceptance limits are the grid operator's. The defaults below are this
project's choice for a governor-turbine model, in the form grid operators' model guidelines
use (AEMO's Power System Model Guidelines, for example, judge mean absolute errors in the
transient windows and mean errors in steady state as a share of the change): 10 % of the
change in the transient window, 5 % in steady state, 25 % at the worst sample, and the
operating point before the disturbance within 0.03 pu. Set the ones your grid code asks for.
"""

from __future__ import annotations

from pydantic import Field, field_validator

from .base import SIGNALS, _Model


class Tolerance(_Model):
    """How far the model may be from a test's signal and still be adequate.

    Errors are of the changes from the pre-disturbance level (the transducers' offsets
    removed), low-pass filtered at ``filter_hz`` (the measurement noise is not a model
    error), as a share of the measured change (its peak-to-peak range for a sinus or a sweep).
    """

    transient_mae: float = Field(
        0.10, gt=0, le=10,
        description="Mean absolute error in the transient window [share of the change].")
    steady_me: float = Field(
        0.05, gt=0, le=10,
        description="Magnitude of the mean error in the steady-state window [share of the change].")
    max_error: float = Field(
        0.25, gt=0, le=10,
        description="Largest error after the disturbance [share of the change].")
    initial_pu: float = Field(
        0.03, gt=0, le=1,
        description="Difference of the levels before the disturbance (the stroke for the "
        "power, the PID output) [pu of the signal's base].")
    min_change: float | None = Field(
        None, gt=0, le=1e6,
        description="In a record without a designed step (a play-back, a file), the least "
        "change the errors are a share of, in the signal's engineering unit (MW, m, % "
        "stroke, m3/s, Hz): a signal that barely moves is judged in engineering units; 5 % "
        "of the signal's base if absent.")


class Validation(_Model):
    """The tolerances the plan's model is judged against, and the diagnosis' search."""

    tolerance: Tolerance = Field(default_factory=Tolerance,
                                 description="Tolerances of every signal, unless overridden.")
    signals: dict[str, Tolerance] = Field(
        {}, max_length=len(SIGNALS),
        description="Tolerances of one signal (TU_pelec, gate, pid_out, freq_dev), "
        "replacing the default ones.")
    filter_hz: float = Field(
        2.0, gt=0, le=50,
        description="Low-pass (fifth-order Butterworth, zero phase) of the errors judged [Hz].")
    transient_share: float = Field(
        1 / 3, gt=0, le=1,
        description="The transient window's length, as a share of the record after the "
        "disturbance (IEC 61400-27-2 leaves it to the test); the steady-state window is "
        "the rest. A sinus or a sweep is transient throughout.")
    search_step_s: float = Field(
        0.005, ge=1e-5, le=0.01,
        description="Integration step of the diagnosis' search (its grid and least squares) "
        "when it is coarser than the plan's [s]; every cost that decides is computed at the "
        "plan's step.")

    @field_validator("signals")
    @classmethod
    def _known(cls, v: dict) -> dict:
        for name in v:
            if name not in SIGNALS:
                raise ValueError(f"unknown signal {name!r}; expected one of {', '.join(SIGNALS)}")
        return v

    def tolerance_of(self, signal: str) -> Tolerance:
        """The tolerance of ``signal``: its own if the plan sets one, else the default."""
        return self.signals.get(signal, self.tolerance)
