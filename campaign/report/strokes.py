"""The stroke check of a plan's tests (the daily planning's first page and ``campaign plan``).

Each test's planned initial stroke is checked against the model's steady-state stroke at its
power and head (:func:`stroke_check`): more than :data:`STROKE_TOLERANCE_PCT` percentage
points apart is a warning, on the printout and in ``campaign plan``.
"""

from __future__ import annotations

from dataclasses import dataclass

STROKE_TOLERANCE_PCT = 3.0
"""Largest difference between a test's planned initial stroke and the model's steady-state
stroke at its power and head [percentage points of stroke] before a warning. A few points:
the example's planned strokes are within 1.5 points of the model where the plan's head is
the methodology's; 7.6 points (76 % planned, 68.4 % from the model at 66 m) is a wrong
calibration, characteristic or head, to be found before the test, not after it."""


@dataclass(frozen=True)
class StrokeWarning:
    """A test whose planned initial stroke and the model's differ by more than the tolerance.

    Attributes
    ----------
    test : int
        The test's number.
    planned_pct, model_pct : float
        The plan's initial stroke and the model's steady-state stroke at the test's power
        and head [%].
    power_mw, gross_head_m : float
        The operating point the model's stroke is for.
    tolerance_pct : float
        The accepted difference [percentage points].
    """

    test: int
    planned_pct: float
    model_pct: float
    power_mw: float
    gross_head_m: float
    tolerance_pct: float

    @property
    def difference_pct(self) -> float:
        """Planned minus model [percentage points]."""
        return self.planned_pct - self.model_pct

    @property
    def short(self) -> str:
        """The warning beside the test's row (which gives both strokes): what to do."""
        return (f"{abs(self.difference_pct):.1f} points from the model's: check the stroke "
                "calibration or the characteristic before the test")

    @property
    def text(self) -> str:
        """The warning in one sentence: the test, both strokes, what to do."""
        return (f"Test #{self.test}: planned initial stroke {self.planned_pct:.1f} %, model "
                f"{self.model_pct:.1f} % at {self.power_mw:g} MW and {self.gross_head_m:g} m "
                f"gross head ({abs(self.difference_pct):.1f} points apart, more than "
                f"{self.tolerance_pct:g}): check the stroke calibration or the turbine "
                "characteristic before the test")


def stroke_check(test: int, planned_pct: float | None, model_pct: float, power_mw: float,
                 gross_head_m: float, tolerance_pct: float = STROKE_TOLERANCE_PCT
                 ) -> StrokeWarning | None:
    """The warning of a test whose planned initial stroke is more than ``tolerance_pct``
    points from the model's, or None.

    Parameters
    ----------
    test : int
        The test's number.
    planned_pct : float or None
        The plan's initial stroke [%] (``operating_point.stroke_pct``); None: nothing to check.
    model_pct : float
        The model's steady-state stroke at the test's power and head [%]
        (:func:`campaign.model.steady_state.initial_conditions`).
    power_mw, gross_head_m : float
        The operating point [MW], [m], for the text.
    tolerance_pct : float
        The accepted difference [percentage points] (:data:`STROKE_TOLERANCE_PCT`).
    """
    if planned_pct is None or abs(planned_pct - model_pct) <= tolerance_pct:
        return None
    return StrokeWarning(test, float(planned_pct), float(model_pct), float(power_mw),
                         float(gross_head_m), float(tolerance_pct))


def model_strokes(plan) -> dict:
    """Each test's initial conditions from the model, by number
    (:func:`campaign.model.steady_state.initial_conditions`).

    Raises
    ------
    SimulationError
        An operating point the model cannot reach.
    """
    from ..model.steady_state import initial_conditions

    return {t.number: initial_conditions(plan, t)[0] for t in plan.tests}


def planned_power_mw(test, ic) -> float:
    """The test's P0 as the plan gives it (the model's when the plan gives a stroke only)."""
    power = test.operating_point.power_mw
    return ic.power_mw if power is None else power


def stroke_warnings(plan, initial=None) -> list[StrokeWarning]:
    """The stroke warnings of a plan's tests, in the plan's order (see :func:`stroke_check`);
    ``initial``: their initial conditions by number, if computed already."""
    initial = initial or model_strokes(plan)
    out = []
    for t in plan.tests:
        ic = initial[t.number]
        w = stroke_check(t.number, ic.stroke_pct_planned, ic.stroke_pct,
                         planned_power_mw(t, ic), ic.gross_head_m)
        if w is not None:
            out.append(w)
    return out
