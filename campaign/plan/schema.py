"""The plan language: typed models of a test campaign's YAML file.

Every key carries its unit in its name. Per unit is a unit too, and it has one base per
quantity throughout the project:

* power, droop, load steps, ``dpm_dw``, damping: **rated turbine power**
  (``unit.rated_turbine_power_mw``, the power at full stroke and rated head, Equations 8-10);
* frequency and speed: **rated frequency** (``unit.rated_frequency_hz``);
* head: **rated net head** (``unit.rated_net_head_m``); flow: **rated flow**
  (``unit.rated_flow_m3s``);
* gate: **servomotor stroke**, 0 pu at ``stroke_closed_mm`` and 1 pu at ``stroke_open_mm``;
* generator reactances and the inertia constant as the manufacturer gives them, on
  **rated MVA** (``unit.rated_mva``); the simulator converts them.

Every value a later command needs is checked here, when the plan loads: the types strictly
(a boolean or a text is not a number), every number within physical bounds (no NaN, no
infinity), texts printable and of a sane length, and the cross-field checks of the models'
validators (a filter below the record's Nyquist frequency, a record that holds the samples
its analysis needs, anticipated results the analysis can compute...).
"""

from __future__ import annotations

import datetime as _dt
import difflib
import math
import re
from pathlib import PurePosixPath, PureWindowsPath
from typing import Annotated, Literal

import numpy as np
from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    StringConstraints,
    field_validator,
    model_validator,
)

from ..analysis.scope import METRIC_SCOPE, families
from ..model.hydraulics import G_M_S2, tank_filling_time_s
from ..model.hydraulics import water_starting_time_s as _tw_from_conduits

SIGNALS = (
    "freq_dev",
    "pid_out",
    "gate",
    "TU_pelec",
    "TU_pmec",
    "Sim_pmec",
    "Sim_pelec",
    "head",
    "flow",
    "pss_dv",
    "pmec",
)
"""The simulator's and the bench's signals, by their bench names (units: pu)."""

METRICS = tuple(METRIC_SCOPE)
"""The metrics an anticipated result can check (:data:`campaign.analysis.results.METRICS`)."""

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
_POWER_MW = {"gt": 0, "le": 1500}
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


# --------------------------------------------------------------------------- campaign


class CampaignInfo(_Model):
    """Who, where and when."""

    title: Name = Field(description="Title of the campaign and of its report.")
    plant: Name = Field(description="Power plant name.")
    unit: Name = Field(description="Unit (generating group) name or number.")
    engineer: Name = Field(description="Engineer in charge.")
    start_date: _dt.date = Field(
        ge=DATES[0], le=DATES[1], description="First test day (YYYY-MM-DD)."
    )
    days: int = Field(1, ge=1, le=366, description="Number of test days.")
    hours_per_day: float = Field(8.0, gt=0, le=24, description="Working hours per test day [h].")
    revision: Name = Field("A", description="Report revision.")


# --------------------------------------------------------------------------- unit


class Conduit(_Model):
    """One segment of pressurized conduit (Equation 1)."""

    name: Label = Field("", description="Segment name (intake, tunnel, penstock...).")
    length_m: float = Field(gt=0, le=100_000, description="Length of the segment [m].")
    area_m2: float = Field(gt=0, le=10_000, description="Cross-section area of the segment [m2].")


_Coefficient = Annotated[float, Field(ge=-1000, le=1000)]


class PolynomialCharacteristics(_Model):
    """Steady-state characteristics at rated head as cubic polynomials (Equations 8-10).

    Coefficients are per unit, highest power first (``numpy.polyval`` order).
    """

    flow_vs_stroke: list[_Coefficient] = Field(
        min_length=2, max_length=16,
        description="Q(G): flow [pu] against stroke [pu] (Equation 8).",
    )
    power_vs_flow: list[_Coefficient] = Field(
        min_length=2, max_length=16,
        description="P(Q): power [pu] against flow [pu] (Equation 9).",
    )
    power_vs_stroke: list[_Coefficient] | None = Field(
        None,
        min_length=2,
        max_length=16,
        description="P(G): power [pu] against stroke [pu] (Equation 10); only for comparisons.",
    )

    @model_validator(mode="after")
    def _check(self) -> PolynomialCharacteristics:
        # by definition the rated flow and power are those of the full gate at rated head
        full = float(np.polyval(self.flow_vs_stroke, 1.0))
        if not 0.25 <= full <= 4.0:
            raise ValueError(
                f"flow_vs_stroke: gives {full:.4g} pu at full stroke (G = 1); expected about 1 pu "
                "(the rated flow is the full gate's), from 0.25 to 4"
            )
        rated = float(np.polyval(self.power_vs_flow, 1.0))
        if not 0.25 <= rated <= 4.0:
            raise ValueError(
                f"power_vs_flow: gives {rated:.4g} pu at rated flow (Q = 1); expected about 1 pu "
                "(the rated power is the rated flow's at rated head), from 0.25 to 4"
            )
        return self


class TableCharacteristics(_Model):
    """Steady-state characteristics at rated head as a table like Table 1.

    Give the stroke either in mm (``stroke_mm``, converted with the stroke calibration) or in
    percent (``stroke_pct``). Flow and power must rise with the stroke; between rows the
    model interpolates with a monotone cubic (PCHIP).
    """

    stroke_mm: list[Annotated[float, Field(ge=-10_000, le=10_000)]] | None = Field(
        None, max_length=1000, description="Servomotor stroke [mm]."
    )
    stroke_pct: list[float] | None = Field(
        None, max_length=1000, description="Servomotor stroke [%], from 0 to 100."
    )
    flow_m3s: list[Annotated[float, Field(ge=0, le=10_000)]] = Field(
        max_length=1000, description="Water flow at rated head [m3/s]."
    )
    power_mw: list[Annotated[float, Field(ge=-1500, le=1500)]] = Field(
        max_length=1000, description="Turbine power at rated head [MW]."
    )

    @model_validator(mode="after")
    def _check(self) -> TableCharacteristics:
        if (self.stroke_mm is None) == (self.stroke_pct is None):
            got = "both" if self.stroke_mm is not None else "neither"
            raise ValueError(
                f"got {got} of stroke_mm and stroke_pct; expected exactly one of stroke_mm [mm] "
                "or stroke_pct [%]"
            )
        stroke = "stroke_mm" if self.stroke_mm is not None else "stroke_pct"
        n = len(getattr(self, stroke))
        if n < 3 or len(self.flow_m3s) != n or len(self.power_mw) != n:
            raise ValueError(
                f"got {n} {stroke}, {len(self.flow_m3s)} flow_m3s and {len(self.power_mw)} "
                f"power_mw rows; expected the same number of rows, at least 3"
            )
        if self.stroke_pct is not None:
            outside = [s for s in self.stroke_pct if not 0.0 <= s <= 100.0]
            if outside:
                raise ValueError(
                    f"stroke_pct: {outside} outside the stroke calibration; expected strokes "
                    "from 0 % (stroke_closed_mm) to 100 % (stroke_open_mm)"
                )
        if self.stroke_mm is not None:
            steps = np.diff(self.stroke_mm)
            if not (np.all(steps > 0) or np.all(steps < 0)):
                raise ValueError(
                    f"stroke_mm: {self.stroke_mm} is not in order; expected strokes that move "
                    "strictly from the closed to the open gate, row after row"
                )
        for name in ("stroke_pct", "flow_m3s", "power_mw"):
            values = getattr(self, name)
            if values is None:
                continue
            bad = np.nonzero(np.diff(values) <= 0)[0]
            if bad.size:
                i = int(bad[0])
                raise ValueError(
                    f"{name}: row {i + 2} ({values[i + 1]:g}) is not above row {i + 1} "
                    f"({values[i]:g}); expected values that increase strictly from row to row"
                )
        if self.power_mw[-1] <= 0:
            raise ValueError(
                f"power_mw: the last row gives {self.power_mw[-1]:g} MW; expected a positive "
                "power at the largest stroke"
            )
        return self


class Characteristics(_Model):
    """Either ``polynomial`` (Equations 8-10) or ``table`` (Table 1)."""

    polynomial: PolynomialCharacteristics | None = None
    table: TableCharacteristics | None = None

    @model_validator(mode="after")
    def _one(self) -> Characteristics:
        if (self.polynomial is None) == (self.table is None):
            got = "both" if self.table is not None else "neither"
            raise ValueError(f"got {got} of 'polynomial' and 'table'; expected exactly one")
        return self


class Unit(_Model):
    """Preparation data of the turbine model (methodology, section 3)."""

    rated_mva: float = Field(
        ge=0.01, le=2000, description="Generator rated apparent power [MVA]."
    )
    rated_turbine_power_mw: float = Field(
        ge=0.01, le=1500,
        description="Rated turbine power [MW]: the power base of every per-unit power.",
    )
    rated_net_head_m: float = Field(description="Rated net head Hr [m]: the head base.", **_HEAD_M)
    rated_flow_m3s: float = Field(
        ge=0.001, le=5000,
        description="Rated flow Qr [m3/s], at full gate and rated head: the flow base.",
    )
    rated_efficiency_pu: float = Field(
        ge=0.3, le=1, description="Turbine efficiency at full gate and rated head [pu]."
    )
    rated_frequency_hz: float = Field(60.0, ge=10, le=100, description="Rated frequency [Hz].")
    gross_head_m: float = Field(description="Gross head of the plant [m].", **_HEAD_M)
    head_loss_at_rated_flow_m: float = Field(
        ge=0, le=2000, description="Head loss at rated flow [m] (Equations 2-3)."
    )
    water_starting_time_s: float | None = Field(
        None, ge=0.01, le=20,
        description="Water starting time Tw [s]; computed from `conduits` if absent.",
    )
    conduits: list[Conduit] | None = Field(
        None, max_length=100,
        description="Pressurized conduit segments, to compute Tw by Equation 1.",
    )
    inertia_constant_s: float = Field(
        ge=0.1, le=30, description="Inertia constant H of the unit [s] on rated MVA."
    )
    xq_pu: float = Field(
        ge=0.01, le=5, description="Quadrature-axis reactance Xq [pu on rated MVA]."
    )
    ra_pu: float = Field(ge=0, le=1, description="Armature resistance Ra [pu on rated MVA].")
    a12: float = Field(
        0.0, ge=-10, le=10,
        description="Flow variation with speed deviation, Equation 5 [pu flow / pu speed].",
    )
    ab22: float = Field(
        0.0, ge=-10, le=10,
        description="Power variation with speed deviation, Equation 7 [pu power / pu speed].",
    )
    stroke_closed_mm: float = Field(
        ge=-10_000, le=10_000, description="Servomotor stroke at 0 % (gate closed) [mm]."
    )
    stroke_open_mm: float = Field(
        ge=-10_000, le=10_000, description="Servomotor stroke at 100 % (gate open) [mm]."
    )
    characteristics: Characteristics = Field(
        description="Steady-state characteristics at rated head."
    )

    @model_validator(mode="after")
    def _check(self) -> Unit:
        if abs(self.stroke_open_mm - self.stroke_closed_mm) < 1.0:
            raise ValueError(
                f"stroke_open_mm: {self.stroke_open_mm:g} mm is within 1 mm of stroke_closed_mm "
                f"({self.stroke_closed_mm:g} mm); expected the strokes of the open and the closed "
                "gate to differ by at least 1 mm"
            )
        if self.water_starting_time_s is None and not self.conduits:
            raise ValueError(
                "water_starting_time_s: missing, and no conduits to compute it; expected "
                "water_starting_time_s [s] or the conduits (Equation 1)"
            )
        if self.water_starting_time_s is None and not 0.01 <= self.tw_s <= 20:
            raise ValueError(
                f"conduits: give Tw = {self.tw_s:.4g} s by Equation 1 (Qr / (g Hr) sum L/A); "
                "expected a water starting time from 0.01 to 20 s: check the lengths and areas"
            )
        table = self.characteristics.table
        if table is not None and table.stroke_mm is not None:
            lo, hi = sorted((self.stroke_closed_mm, self.stroke_open_mm))
            outside = [s for s in table.stroke_mm if not lo - 1e-9 <= s <= hi + 1e-9]
            if outside:
                raise ValueError(
                    f"characteristics.table.stroke_mm: {outside} outside the stroke calibration; "
                    f"expected strokes from stroke_closed_mm ({self.stroke_closed_mm:g} mm) to "
                    f"stroke_open_mm ({self.stroke_open_mm:g} mm)"
                )
            if np.any(np.diff(self.stroke_pu(table.stroke_mm)) <= 0):
                raise ValueError(
                    f"characteristics.table.stroke_mm: the rows run from the open to the closed "
                    f"gate (stroke_closed_mm {self.stroke_closed_mm:g} mm, stroke_open_mm "
                    f"{self.stroke_open_mm:g} mm); expected rows from the closed to the open gate"
                )
        if self.gross_head_m <= self.head_loss_at_rated_flow_m:
            raise ValueError(
                f"gross_head_m: {self.gross_head_m:g} m is not above head_loss_at_rated_flow_m "
                f"({self.head_loss_at_rated_flow_m:g} m); expected a gross head above the loss"
            )
        head_problem = self.check_gross_head(self.gross_head_m)
        if head_problem:
            raise ValueError(f"gross_head_m: {head_problem}")
        hydraulic_mw = 1000.0 * G_M_S2 * self.rated_flow_m3s * self.rated_net_head_m * (
            self.rated_efficiency_pu) / 1e6
        ratio = self.rated_turbine_power_mw / hydraulic_mw
        if not POWER_CHECK[0] <= ratio <= POWER_CHECK[1]:
            raise ValueError(
                f"rated_turbine_power_mw: {self.rated_turbine_power_mw:g} MW is {ratio:.3g} times "
                f"rho g Qr Hr eta = {hydraulic_mw:.4g} MW (rated_flow_m3s "
                f"{self.rated_flow_m3s:g}, rated_net_head_m {self.rated_net_head_m:g}, "
                f"rated_efficiency_pu {self.rated_efficiency_pu:g}); expected "
                f"{POWER_CHECK[0]:g} to {POWER_CHECK[1]:g} times: check the units"
            )
        if not 0.2 <= self.rated_turbine_power_mw / self.rated_mva <= 2.0:
            raise ValueError(
                f"rated_turbine_power_mw: {self.rated_turbine_power_mw:g} MW for a generator of "
                f"{self.rated_mva:g} MVA; expected 0.2 to 2 times rated_mva"
            )
        if table is not None and table.flow_m3s[-1] > 4.0 * self.rated_flow_m3s:
            raise ValueError(
                f"characteristics.table.flow_m3s: {table.flow_m3s[-1]:g} m3/s in the last row is "
                f"more than 4 times rated_flow_m3s ({self.rated_flow_m3s:g} m3/s); expected flows "
                "of the same unit (the rated flow is the full gate's)"
            )
        return self

    def check_gross_head(self, gross_head_m: float) -> str | None:
        """Why a gross head [m] is outside what the model takes, or None."""
        lo, hi = (r * self.rated_net_head_m for r in HEAD_RATIO)
        if lo <= gross_head_m <= hi:
            return None
        return (
            f"{gross_head_m:g} m is {gross_head_m / self.rated_net_head_m:.3g} times "
            f"rated_net_head_m ({self.rated_net_head_m:g} m); expected a gross head from "
            f"{HEAD_RATIO[0]:g} to {HEAD_RATIO[1]:g} times the rated net head ({lo:.4g}-{hi:.4g} m)"
        )

    @property
    def tw_s(self) -> float:
        """Water starting time [s]: stated, or computed by Equation 1 from the conduits."""
        if self.water_starting_time_s is not None:
            return self.water_starting_time_s
        return _tw_from_conduits(
            self.rated_flow_m3s,
            self.rated_net_head_m,
            [c.length_m for c in self.conduits],
            [c.area_m2 for c in self.conduits],
        )

    def stroke_pu(self, stroke_mm):
        """Servomotor stroke [mm] to [pu] with the 0 %/100 % calibration."""
        return (np.asarray(stroke_mm, dtype=float) - self.stroke_closed_mm) / (
            self.stroke_open_mm - self.stroke_closed_mm
        )

    def stroke_mm(self, stroke_pu):
        """Servomotor stroke [pu] to [mm]."""
        return self.stroke_closed_mm + np.asarray(stroke_pu, dtype=float) * (
            self.stroke_open_mm - self.stroke_closed_mm
        )


# --------------------------------------------------------------------------- governor


class Governor(_Model):
    """PID speed governor (Figure 5).

    The error is ``e = -(freq_dev + delta_f0) - R (feedback - reference)``; the PID output is
    the gate-stroke set point: ``u = kp e + ki integral(e) + kd s/(1 + Td s) e``, held within
    its limits (the integral stops at a limit: anti-windup).
    """

    kp: float = Field(description="Proportional gain [pu stroke / pu frequency].", **_GAIN)
    ki_per_s: float = Field(description="Integral gain [pu stroke / pu freq / s].", **_GAIN)
    kd_s: float = Field(0.0, description="Derivative gain [pu stroke s / pu freq].", **_GAIN)
    derivative_filter_s: float = Field(
        0.1, description="Time constant Td of the derivative's filter [s].", **_FILTER_S
    )
    permanent_droop_pu: float = Field(
        description="Permanent droop R [pu frequency / pu feedback] (0.05 = 5 %).", **_DROOP
    )
    feedback: Feedback = Field(
        "gate",
        description="Droop feedback: 'gate' (servomotor stroke), 'pid_output' or 'power'.",
    )
    power_transducer_s: float = Field(
        0.0, description="Time constant of the power transducer of the power feedback [s].",
        **_LAG_S,
    )
    frequency_transducer_s: float = Field(
        0.0, description="Time constant of the frequency transducer's filter [s].", **_LAG_S
    )
    dead_band_pu: float = Field(
        0.0, description="Frequency dead band, half width [pu frequency].", **_DEAD_BAND
    )
    output_min_pu: float = Field(
        0.0, ge=-1, le=2, description="Lower limit of the PID output [pu stroke]."
    )
    output_max_pu: float = Field(
        1.0, ge=-1, le=2, description="Upper limit of the PID output [pu stroke]."
    )

    @model_validator(mode="after")
    def _check(self) -> Governor:
        if self.output_min_pu >= self.output_max_pu:
            raise ValueError(
                f"output_max_pu: {self.output_max_pu:g} is not above output_min_pu "
                f"({self.output_min_pu:g}); expected output_min_pu < output_max_pu"
            )
        return self


class GovernorOverride(_Model):
    """Per-test changes of governor settings (tests repeated with other gains)."""

    kp: float | None = Field(None, **_GAIN)
    ki_per_s: float | None = Field(None, **_GAIN)
    kd_s: float | None = Field(None, **_GAIN)
    derivative_filter_s: float | None = Field(None, **_FILTER_S)
    permanent_droop_pu: float | None = Field(None, **_DROOP)
    dead_band_pu: float | None = Field(None, **_DEAD_BAND)


# --------------------------------------------------------------------------- servo


class ValveCharacteristic(_Model):
    """Distributing valve curve (Figure 7): servomotor speed against valve opening."""

    opening_pu: list[Annotated[float, Field(ge=-10, le=10)]] = Field(
        max_length=1000, description="Distributing valve opening [pu], increasing."
    )
    speed_pu_per_s: list[Annotated[float, Field(ge=-10, le=10)]] = Field(
        max_length=1000, description="Servomotor speed [pu stroke/s]."
    )

    @model_validator(mode="after")
    def _check(self) -> ValveCharacteristic:
        if len(self.opening_pu) != len(self.speed_pu_per_s) or len(self.opening_pu) < 2:
            raise ValueError(
                f"got {len(self.opening_pu)} opening_pu and {len(self.speed_pu_per_s)} "
                "speed_pu_per_s values; expected the same number, at least 2"
            )
        if np.any(np.diff(self.opening_pu) <= 0):
            raise ValueError(
                f"opening_pu: {self.opening_pu} does not increase; expected strictly "
                "increasing openings"
            )
        if np.any(np.diff(self.speed_pu_per_s) < 0):
            raise ValueError(
                f"speed_pu_per_s: {self.speed_pu_per_s} decreases; expected speeds that do "
                "not decrease with the opening"
            )
        return self


class Servo(_Model):
    """Gate servomotor chain (Figure 6): distributing valve, rate and position limits."""

    valve_gain_per_s: float = Field(
        ge=0.01, le=100, description="Gain of the position loop [pu stroke/s per pu stroke error]."
    )
    valve_time_constant_s: float = Field(
        0.0, ge=0, le=10, description="Distributing valve time constant [s]."
    )
    valve_characteristic: ValveCharacteristic | None = Field(
        None, description="Valve curve (Figure 7); linear (speed = opening) if absent."
    )
    opening_rate_pu_per_s: float = Field(
        ge=0.001, le=10, description="Maximum opening speed [pu/s]."
    )
    closing_rate_pu_per_s: float = Field(
        ge=0.001, le=10, description="Maximum closing speed [pu/s], a positive number."
    )
    position_min_pu: float = Field(0.0, ge=-0.5, le=1.5, description="Lowest stroke [pu].")
    position_max_pu: float = Field(1.0, ge=-0.5, le=1.5, description="Highest stroke [pu].")

    @model_validator(mode="after")
    def _check(self) -> Servo:
        if self.position_min_pu >= self.position_max_pu:
            raise ValueError(
                f"position_max_pu: {self.position_max_pu:g} is not above position_min_pu "
                f"({self.position_min_pu:g}); expected position_min_pu < position_max_pu"
            )
        return self


# --------------------------------------------------------------------------- island, grid, PSS


class Island(_Model):
    """Closed-loop island emulation of the bench."""

    load_damping_pu: float = Field(
        0.0, ge=0, le=100, description="Load damping D [pu power / pu frequency]."
    )
    dpm_dw_pu: float = Field(
        0.0, ge=-100, le=100,
        description="Sim_pmec = TU_pelec + dpm_dw x frequency deviation [pu/pu].",
    )
    freq_dev_min_pu: float = Field(
        -0.05, ge=-0.5, le=0.5, description="Lower frequency-deviation limit [pu]."
    )
    freq_dev_max_pu: float = Field(
        0.05, ge=-0.5, le=0.5, description="Upper frequency-deviation limit [pu]."
    )
    emulation: Literal["bench", "island"] = Field(
        "bench",
        description="'bench': the unit stays on the grid and the bench integrates the island; "
        "'island': the unit really supplies the load alone (off-line study).",
    )

    @model_validator(mode="after")
    def _check(self) -> Island:
        if not self.freq_dev_min_pu < 0 < self.freq_dev_max_pu:
            raise ValueError(
                f"got freq_dev_min_pu {self.freq_dev_min_pu:g} and freq_dev_max_pu "
                f"{self.freq_dev_max_pu:g}; expected freq_dev_min_pu < 0 < freq_dev_max_pu"
            )
        return self


class Grid(_Model):
    """The stiff grid the unit is connected to during the tests (electric power swings)."""

    reactance_pu: float = Field(
        0.25, ge=0, le=10,
        description="Transformer and grid reactance seen by the unit [pu on rated MVA].",
    )
    damping_pu: float = Field(
        10.0, ge=0, le=1000,
        description="Damping of the electromechanical mode [pu power / pu speed].",
    )


class LeadLag(_Model):
    lead_s: float = Field(ge=0, le=100, description="Lead time constant [s].")
    lag_s: float = Field(ge=0.001, le=100, description="Lag time constant [s].")


class PssBand(_Model):
    """One band of a (multi-band) PSS: washout, gain, up to two lead-lags."""

    name: Label = Field("low", description="Band name (low, intermediate, high).")
    washout_s: float = Field(ge=0.01, le=100, description="Washout time constant Tw [s].")
    gain_pu: float = Field(
        ge=-1000, le=1000, description="Band gain Ks [pu voltage / pu speed]."
    )
    lead_lags: list[LeadLag] = Field(
        default_factory=list, max_length=2, description="Lead-lag stages."
    )


class Pss(_Model):
    """PSS emulation in the closed loop (Figure 21, Table 2)."""

    bands: list[PssBand] = Field(min_length=1, max_length=3, description="PSS bands, summed.")
    output_limit_pu: float = Field(
        0.1, gt=0, le=1, description="PSS output limit [pu voltage]."
    )
    exciter_gain_pu: float = Field(
        gt=0, le=2000, description="Static exciter proportional gain KA [pu/pu]."
    )
    voltage_transducer_s: float = Field(
        0.02, ge=0.001, le=10, description="Voltage transducer time constant TR [s]."
    )
    load_voltage_coefficient_np: float = Field(
        ge=-10, le=10,
        description="Np: load power variation with voltage [pu power / pu voltage].",
    )


# --------------------------------------------------------------------------- bench, simulation, extensions


class Bench(_Model):
    """The test bench's power estimates (section 6.4)."""

    pelec_filter_s: float = Field(
        0.02, ge=0, le=10, description="First-order filter of TU_pelec [s]."
    )
    pmec_estimator_s: float = Field(
        0.15, ge=0.001, le=10,
        description="Filter of the accelerating-power estimate of TU_pmec [s].",
    )


class Simulation(_Model):
    """Numerical settings of the simulator."""

    step_s: float = Field(
        0.001, ge=1e-5, le=0.01, description="Fixed integration step [s], 10 us to 10 ms."
    )
    sample_rate_hz: float = Field(
        100.0, ge=1, le=10_000, description="Sample rate of the traces [Hz]."
    )
    turbine_model: Literal["characteristic", "ieee", "linear"] = Field(
        "characteristic",
        description="'characteristic': the methodology's model (Equations 4-10); 'ieee': "
        "the classical IEEE nonlinear model with At and no-load flow; 'linear': the ideal "
        "turbine (1 - Tw s)/(1 + 0.5 Tw s).",
    )

    @model_validator(mode="after")
    def _check(self) -> Simulation:
        n = 1.0 / (self.sample_rate_hz * self.step_s)
        if abs(n - round(n)) > 1e-9 or round(n) < 1:
            raise ValueError(
                f"step_s: {self.step_s:g} s gives {n:g} steps per sample at sample_rate_hz "
                f"{self.sample_rate_hz:g}; expected 1/(sample_rate_hz x step_s) a whole number"
            )
        return self


class ElasticWaterColumn(_Model):
    """Elastic penstock: the wave travels from the reservoir (or surge tank) to the turbine."""

    wave_travel_time_s: float = Field(
        ge=0.001, le=10, description="Wave travel time Te = L / a along the penstock [s]."
    )
    segments: int = Field(10, ge=2, le=64, description="Number of lumped segments.")


class SurgeTank(_Model):
    """Surge tank between a headrace tunnel and the penstock.

    With a surge chamber, the unit's ``water_starting_time_s`` is the penstock's (from the
    chamber to the turbine) and the chamber's level is the penstock's available head h_in.
    The tunnel's head loss is a part of the unit's ``head_loss_at_rated_flow_m`` (the measured
    gross-to-net loss), so the steady state is that of the plan without a tank.
    """

    # the physics is in the tunnel's water starting time and the tank's filling time, checked
    # with the unit's rated flow and head (Plan); the dimensions only need to be positive
    # (validation's surge-tank hypothesis writes a 1 m2 tunnel of the length its Tw needs)
    tunnel_length_m: float = Field(gt=0, le=1e10, description="Headrace tunnel length [m].")
    tunnel_area_m2: float = Field(gt=0, le=1e6, description="Headrace tunnel section [m2].")
    tank_area_m2: float = Field(gt=0, le=1e9, description="Surge chamber section [m2].")
    tunnel_head_loss_m: float = Field(
        0.0, ge=0, le=2000,
        description="Part of the head loss at rated flow that occurs in the tunnel [m].",
    )


class TailwaterRise(_Model):
    """Tailwater level rising with the turbine flow (lowers the net head)."""

    rise_m_per_m3s: float = Field(
        ge=0, le=1, description="Tailwater rise per flow change [m per m3/s]."
    )
    lag_s: float = Field(
        0.0, ge=0, le=3600, description="Time constant of the level's change [s]."
    )


class Extensions(_Model):
    """Model extensions, all off by default. Off, each is exactly the baseline model."""

    servo_dead_time_s: float = Field(
        0.0, ge=0, le=10, description="Dead time between the PID output and the servomotor [s]."
    )
    backlash_pu: float = Field(
        0.0, ge=0, le=0.5,
        description="Linkage backlash between servomotor and wicket gates [pu stroke].",
    )
    elastic_water_column: ElasticWaterColumn | None = None
    surge_tank: SurgeTank | None = None
    tailwater_rise: TailwaterRise | None = None
    power_transducer_lag_s: float = Field(
        0.0, description="Extra first-order lag of the recorded and fed-back power [s].", **_LAG_S
    )
    frequency_transducer_lag_s: float = Field(
        0.0, description="Extra first-order lag of the frequency signal into the governor [s].",
        **_LAG_S,
    )


# --------------------------------------------------------------------------- tests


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

    @model_validator(mode="after")
    def _check(self) -> Expectation:
        if self.metric is None:
            if self.text is None:
                raise ValueError("got neither metric nor text; expected a metric to check or a text")
            if any(v is not None for v in (self.expected, self.tolerance, self.min, self.max)):
                raise ValueError("metric: missing; expected, tolerance, min and max need a metric")
            if self.signal is not None:
                raise ValueError("metric: missing; a signal needs a metric computed on it")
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


ChannelUnit = Literal["pu", "MW", "Hz", "mHz", "mm", "%", "m", "m3/s", "kV", "V", "s"]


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
        if kind == "file":
            want = "closed_loop" if self.disturbance.target == "load" else "open_loop"
            if self.mode != want:
                raise ValueError(
                    f"disturbance.target: a file signal driving {self.disturbance.target} needs "
                    f"mode {want} (the test's mode is {self.mode}); expected mode {want}"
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


# --------------------------------------------------------------------------- plan


class Plan(_Model):
    """A whole test campaign."""

    campaign: CampaignInfo = Field(description="Title, plant, unit, engineer and test days.")
    unit: Unit = Field(description="Preparation data of the turbine model (section 3).")
    governor: Governor = Field(description="PID speed governor settings (Figure 5).")
    servo: Servo = Field(description="Gate servomotor chain (Figures 6-7).")
    island: Island = Field(default_factory=Island, description="Closed-loop island emulation.")
    grid: Grid = Field(default_factory=Grid, description="The grid the unit swings against.")
    pss: Pss | None = Field(None, description="PSS emulation (Figure 21, Table 2).")
    bench: Bench = Field(default_factory=Bench, description="The bench's power estimates.")
    simulation: Simulation = Field(default_factory=Simulation, description="Numerical settings.")
    extensions: Extensions = Field(default_factory=Extensions,
                                   description="Model extensions, all off by default.")
    steady_state: SteadyState = Field(default_factory=SteadyState,
                                      description="Steady-state monitoring points (section 6.2).")
    tests: list[Test] = Field(min_length=1, max_length=1000,
                              description="The numbered tests (section 6).")

    @model_validator(mode="after")
    def _check(self) -> Plan:
        u, sim = self.unit, self.simulation
        first: dict[int, int] = {}
        for i, t in enumerate(self.tests):
            if t.number in first:
                raise ValueError(
                    f"tests[{i}].number: test #{t.number} is repeated (also tests[{first[t.number]}]);"
                    " expected each test number once"
                )
            first[t.number] = i
        for i, t in enumerate(self.tests):
            if t.pss and self.pss is None:
                raise ValueError(
                    f"tests[{i}].pss: test #{t.number} has pss: true but the plan has no 'pss' "
                    "section; expected a 'pss' section (Table 2), or pss: false"
                )
            if t.day is not None and t.day > self.campaign.days:
                raise ValueError(
                    f"tests[{i}].day: test #{t.number} is on day {t.day} but campaign.days is "
                    f"{self.campaign.days}; expected a day from 1 to {self.campaign.days}"
                )
            problem = t.record_problem(sim.sample_rate_hz, sim.step_s)
            if problem is not None:
                key, text = problem
                raise ValueError(f"tests[{i}].{key}: test #{t.number}: {text}")
            op = t.operating_point
            if op.gross_head_m is not None:
                head_problem = u.check_gross_head(op.gross_head_m)
                if head_problem:
                    raise ValueError(
                        f"tests[{i}].operating_point.gross_head_m: test #{t.number}: {head_problem}"
                    )
            if abs(t.panel.delta_p0_mw) > u.rated_turbine_power_mw:
                raise ValueError(
                    f"tests[{i}].panel.delta_p0_mw: test #{t.number} changes the load reference "
                    f"by {t.panel.delta_p0_mw:g} MW, more than rated_turbine_power_mw "
                    f"({u.rated_turbine_power_mw:g} MW); expected at most the rated power either way"
                )
            d = t.disturbance
            if d.kind == "load_step" and op.power_mw is not None:
                after_mw = op.power_mw + d.amplitude_pu * u.rated_turbine_power_mw
                if after_mw <= 0:
                    raise ValueError(
                        f"tests[{i}].disturbance.amplitude_pu: test #{t.number}'s load step of "
                        f"{d.amplitude_pu:g} pu ({d.amplitude_pu * u.rated_turbine_power_mw:g} MW) "
                        f"from {op.power_mw:g} MW leaves the island a load of {after_mw:g} MW; "
                        "expected a step that leaves a positive load"
                    )
        if self.steady_state.gross_head_m is not None:
            head_problem = u.check_gross_head(self.steady_state.gross_head_m)
            if head_problem:
                raise ValueError(f"steady_state.gross_head_m: {head_problem}")
        ewc = self.extensions.elastic_water_column
        if ewc is not None:
            seg_s = ewc.wave_travel_time_s / ewc.segments
            if seg_s < 5 * sim.step_s:
                raise ValueError(
                    f"extensions.elastic_water_column.segments: {ewc.segments} segments of "
                    f"{seg_s:.4g} s travel time each are too fine for simulation.step_s "
                    f"{sim.step_s:g} s; expected a segment's travel time of at least "
                    f"5 steps ({5 * sim.step_s:g} s): fewer segments or a smaller step_s"
                )
        tank = self.extensions.surge_tank
        if tank is not None:
            if tank.tunnel_head_loss_m > u.head_loss_at_rated_flow_m:
                raise ValueError(
                    f"extensions.surge_tank.tunnel_head_loss_m: {tank.tunnel_head_loss_m:g} m is "
                    f"more than the unit's head_loss_at_rated_flow_m "
                    f"({u.head_loss_at_rated_flow_m:g} m); expected a part of it"
                )
            tw_tunnel = u.rated_flow_m3s * tank.tunnel_length_m / (
                G_M_S2 * u.rated_net_head_m * tank.tunnel_area_m2)
            if not 0.01 <= tw_tunnel <= 600:
                raise ValueError(
                    f"extensions.surge_tank.tunnel_length_m: the tunnel's {tank.tunnel_length_m:g} "
                    f"m of {tank.tunnel_area_m2:g} m2 give a water starting time of "
                    f"{tw_tunnel:.4g} s (Equation 1 at the unit's rated flow and head); expected "
                    "0.01 to 600 s"
                )
            filling_s = tank_filling_time_s(tank.tank_area_m2, u.rated_net_head_m,
                                            u.rated_flow_m3s)
            if not 1 <= filling_s <= 100_000:
                raise ValueError(
                    f"extensions.surge_tank.tank_area_m2: {tank.tank_area_m2:g} m2 gives a "
                    f"filling time A Hr / Qr of {filling_s:.4g} s at the unit's rated flow and "
                    "head; expected 1 to 100000 s"
                )
        tail = self.extensions.tailwater_rise
        if tail is not None and tail.rise_m_per_m3s * u.rated_flow_m3s > 0.5 * u.rated_net_head_m:
            raise ValueError(
                f"extensions.tailwater_rise.rise_m_per_m3s: {tail.rise_m_per_m3s:g} m per m3/s "
                f"raises the tailwater by {tail.rise_m_per_m3s * u.rated_flow_m3s:.4g} m at rated "
                f"flow; expected at most half the rated net head ({0.5 * u.rated_net_head_m:g} m)"
            )
        return self

    def test(self, number: int) -> Test:
        """The test numbered ``number``."""
        for t in self.tests:
            if t.number == number:
                return t
        raise KeyError(f"no test #{number} in the plan (tests: {[t.number for t in self.tests]})")
