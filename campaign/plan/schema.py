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
"""

from __future__ import annotations

import datetime as _dt
from typing import Annotated, Literal

import numpy as np
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    field_validator,
    model_validator,
)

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

Feedback = Literal["gate", "pid_output", "power"]
PositiveFloat = Annotated[float, Field(gt=0)]
NonNegativeFloat = Annotated[float, Field(ge=0)]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


# --------------------------------------------------------------------------- campaign


class CampaignInfo(_Model):
    """Who, where and when."""

    title: str = Field(description="Title of the campaign and of its report.")
    plant: str = Field(description="Power plant name.")
    unit: str = Field(description="Unit (generating group) name or number.")
    engineer: str = Field(description="Engineer in charge.")
    start_date: _dt.date = Field(description="First test day (YYYY-MM-DD).")
    days: int = Field(1, ge=1, description="Number of test days.")
    hours_per_day: float = Field(8.0, gt=0, le=24, description="Working hours per test day [h].")
    revision: str = Field("A", description="Report revision.")


# --------------------------------------------------------------------------- unit


class Conduit(_Model):
    """One segment of pressurized conduit (Equation 1)."""

    name: str = Field("", description="Segment name (intake, tunnel, penstock...).")
    length_m: PositiveFloat = Field(description="Length of the segment [m].")
    area_m2: PositiveFloat = Field(description="Cross-section area of the segment [m2].")


class PolynomialCharacteristics(_Model):
    """Steady-state characteristics at rated head as cubic polynomials (Equations 8-10).

    Coefficients are per unit, highest power first (``numpy.polyval`` order).
    """

    flow_vs_stroke: list[float] = Field(
        min_length=2, description="Q(G): flow [pu] against stroke [pu] (Equation 8)."
    )
    power_vs_flow: list[float] = Field(
        min_length=2, description="P(Q): power [pu] against flow [pu] (Equation 9)."
    )
    power_vs_stroke: list[float] | None = Field(
        None,
        min_length=2,
        description="P(G): power [pu] against stroke [pu] (Equation 10); only for comparisons.",
    )


class TableCharacteristics(_Model):
    """Steady-state characteristics at rated head as a table like Table 1.

    Give the stroke either in mm (``stroke_mm``, converted with the stroke calibration) or in
    percent (``stroke_pct``). Flow and power must rise with the stroke; between rows the
    model interpolates with a monotone cubic (PCHIP).
    """

    stroke_mm: list[float] | None = Field(None, description="Servomotor stroke [mm].")
    stroke_pct: list[float] | None = Field(None, description="Servomotor stroke [%].")
    flow_m3s: list[float] = Field(description="Water flow at rated head [m3/s].")
    power_mw: list[float] = Field(description="Turbine power at rated head [MW].")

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

    rated_mva: PositiveFloat = Field(description="Generator rated apparent power [MVA].")
    rated_turbine_power_mw: PositiveFloat = Field(
        description="Rated turbine power [MW]: the power base of every per-unit power."
    )
    rated_net_head_m: PositiveFloat = Field(description="Rated net head Hr [m]: the head base.")
    rated_flow_m3s: PositiveFloat = Field(
        description="Rated flow Qr [m3/s], at full gate and rated head: the flow base."
    )
    rated_efficiency_pu: float = Field(
        gt=0, le=1, description="Turbine efficiency at full gate and rated head [pu]."
    )
    rated_frequency_hz: PositiveFloat = Field(60.0, description="Rated frequency [Hz].")
    gross_head_m: PositiveFloat = Field(description="Gross head of the plant [m].")
    head_loss_at_rated_flow_m: NonNegativeFloat = Field(
        description="Head loss at rated flow [m] (Equations 2-3)."
    )
    water_starting_time_s: PositiveFloat | None = Field(
        None, description="Water starting time Tw [s]; computed from `conduits` if absent."
    )
    conduits: list[Conduit] | None = Field(
        None, description="Pressurized conduit segments, to compute Tw by Equation 1."
    )
    inertia_constant_s: PositiveFloat = Field(
        description="Inertia constant H of the unit [s] on rated MVA."
    )
    xq_pu: PositiveFloat = Field(description="Quadrature-axis reactance Xq [pu on rated MVA].")
    ra_pu: NonNegativeFloat = Field(description="Armature resistance Ra [pu on rated MVA].")
    a12: float = Field(
        0.0, description="Flow variation with speed deviation, Equation 5 [pu flow / pu speed]."
    )
    ab22: float = Field(
        0.0, description="Power variation with speed deviation, Equation 7 [pu power / pu speed]."
    )
    stroke_closed_mm: float = Field(description="Servomotor stroke at 0 % (gate closed) [mm].")
    stroke_open_mm: float = Field(description="Servomotor stroke at 100 % (gate open) [mm].")
    characteristics: Characteristics = Field(
        description="Steady-state characteristics at rated head."
    )

    @model_validator(mode="after")
    def _check(self) -> Unit:
        if self.stroke_open_mm == self.stroke_closed_mm:
            raise ValueError(
                f"stroke_open_mm: {self.stroke_open_mm:g} mm equals stroke_closed_mm; expected "
                "the strokes of the open and the closed gate to differ"
            )
        if self.water_starting_time_s is None and not self.conduits:
            raise ValueError(
                "water_starting_time_s: missing, and no conduits to compute it; expected "
                "water_starting_time_s [s] or the conduits (Equation 1)"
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
        return self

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

    kp: NonNegativeFloat = Field(description="Proportional gain [pu stroke / pu frequency].")
    ki_per_s: NonNegativeFloat = Field(description="Integral gain [pu stroke / pu freq / s].")
    kd_s: NonNegativeFloat = Field(0.0, description="Derivative gain [pu stroke s / pu freq].")
    derivative_filter_s: PositiveFloat = Field(
        0.1, description="Time constant Td of the derivative's filter [s]."
    )
    permanent_droop_pu: NonNegativeFloat = Field(
        description="Permanent droop R [pu frequency / pu feedback] (0.05 = 5 %)."
    )
    feedback: Feedback = Field(
        "gate",
        description="Droop feedback: 'gate' (servomotor stroke), 'pid_output' or 'power'.",
    )
    power_transducer_s: NonNegativeFloat = Field(
        0.0, description="Time constant of the power transducer of the power feedback [s]."
    )
    frequency_transducer_s: NonNegativeFloat = Field(
        0.0, description="Time constant of the frequency transducer's filter [s]."
    )
    dead_band_pu: NonNegativeFloat = Field(
        0.0, description="Frequency dead band, half width [pu frequency]."
    )
    output_min_pu: float = Field(0.0, description="Lower limit of the PID output [pu stroke].")
    output_max_pu: float = Field(1.0, description="Upper limit of the PID output [pu stroke].")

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

    kp: NonNegativeFloat | None = None
    ki_per_s: NonNegativeFloat | None = None
    kd_s: NonNegativeFloat | None = None
    derivative_filter_s: PositiveFloat | None = None
    permanent_droop_pu: NonNegativeFloat | None = None
    dead_band_pu: NonNegativeFloat | None = None


# --------------------------------------------------------------------------- servo


class ValveCharacteristic(_Model):
    """Distributing valve curve (Figure 7): servomotor speed against valve opening."""

    opening_pu: list[float] = Field(description="Distributing valve opening [pu], increasing.")
    speed_pu_per_s: list[float] = Field(description="Servomotor speed [pu stroke/s].")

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

    valve_gain_per_s: PositiveFloat = Field(
        description="Gain of the position loop [pu stroke/s per pu stroke error]."
    )
    valve_time_constant_s: NonNegativeFloat = Field(
        0.0, description="Distributing valve time constant [s]."
    )
    valve_characteristic: ValveCharacteristic | None = Field(
        None, description="Valve curve (Figure 7); linear (speed = opening) if absent."
    )
    opening_rate_pu_per_s: PositiveFloat = Field(description="Maximum opening speed [pu/s].")
    closing_rate_pu_per_s: PositiveFloat = Field(
        description="Maximum closing speed [pu/s], a positive number."
    )
    position_min_pu: float = Field(0.0, description="Lowest stroke [pu].")
    position_max_pu: float = Field(1.0, description="Highest stroke [pu].")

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

    load_damping_pu: NonNegativeFloat = Field(
        0.0, description="Load damping D [pu power / pu frequency]."
    )
    dpm_dw_pu: float = Field(
        0.0, description="Sim_pmec = TU_pelec + dpm_dw x frequency deviation [pu/pu]."
    )
    freq_dev_min_pu: float = Field(-0.05, description="Lower frequency-deviation limit [pu].")
    freq_dev_max_pu: float = Field(0.05, description="Upper frequency-deviation limit [pu].")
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

    reactance_pu: NonNegativeFloat = Field(
        0.25, description="Transformer and grid reactance seen by the unit [pu on rated MVA]."
    )
    damping_pu: NonNegativeFloat = Field(
        10.0, description="Damping of the electromechanical mode [pu power / pu speed]."
    )


class LeadLag(_Model):
    lead_s: NonNegativeFloat = Field(description="Lead time constant [s].")
    lag_s: PositiveFloat = Field(description="Lag time constant [s].")


class PssBand(_Model):
    """One band of a (multi-band) PSS: washout, gain, up to two lead-lags."""

    name: str = Field("low", description="Band name (low, intermediate, high).")
    washout_s: PositiveFloat = Field(description="Washout time constant Tw [s].")
    gain_pu: float = Field(description="Band gain Ks [pu voltage / pu speed].")
    lead_lags: list[LeadLag] = Field(
        default_factory=list, max_length=2, description="Lead-lag stages."
    )


class Pss(_Model):
    """PSS emulation in the closed loop (Figure 21, Table 2)."""

    bands: list[PssBand] = Field(min_length=1, max_length=3, description="PSS bands, summed.")
    output_limit_pu: PositiveFloat = Field(0.1, description="PSS output limit [pu voltage].")
    exciter_gain_pu: PositiveFloat = Field(
        description="Static exciter proportional gain KA [pu/pu]."
    )
    voltage_transducer_s: PositiveFloat = Field(
        0.02, description="Voltage transducer time constant TR [s]."
    )
    load_voltage_coefficient_np: float = Field(
        description="Np: load power variation with voltage [pu power / pu voltage]."
    )


# --------------------------------------------------------------------------- bench, simulation, extensions


class Bench(_Model):
    """The test bench's power estimates (section 6.4)."""

    pelec_filter_s: NonNegativeFloat = Field(
        0.02, description="First-order filter of TU_pelec [s]."
    )
    pmec_estimator_s: PositiveFloat = Field(
        0.15, description="Filter of the accelerating-power estimate of TU_pmec [s]."
    )


class Simulation(_Model):
    """Numerical settings of the simulator."""

    step_s: float = Field(
        0.001, ge=1e-5, le=0.01, description="Fixed integration step [s], 10 us to 10 ms."
    )
    sample_rate_hz: PositiveFloat = Field(100.0, description="Sample rate of the traces [Hz].")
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

    wave_travel_time_s: PositiveFloat = Field(
        description="Wave travel time Te = L / a along the penstock [s]."
    )
    segments: int = Field(10, ge=2, le=64, description="Number of lumped segments.")


class SurgeTank(_Model):
    """Surge tank between a headrace tunnel and the penstock.

    With a surge chamber, the unit's ``water_starting_time_s`` is the penstock's (from the
    chamber to the turbine) and the chamber's level is the penstock's available head h_in.
    The tunnel's head loss is a part of the unit's ``head_loss_at_rated_flow_m`` (the measured
    gross-to-net loss), so the steady state is that of the plan without a tank.
    """

    tunnel_length_m: PositiveFloat = Field(description="Headrace tunnel length [m].")
    tunnel_area_m2: PositiveFloat = Field(description="Headrace tunnel section [m2].")
    tank_area_m2: PositiveFloat = Field(description="Surge chamber section [m2].")
    tunnel_head_loss_m: NonNegativeFloat = Field(
        0.0, description="Part of the head loss at rated flow that occurs in the tunnel [m]."
    )


class TailwaterRise(_Model):
    """Tailwater level rising with the turbine flow (lowers the net head)."""

    rise_m_per_m3s: NonNegativeFloat = Field(
        description="Tailwater rise per flow change [m per m3/s]."
    )
    lag_s: NonNegativeFloat = Field(0.0, description="Time constant of the level's change [s].")


class Extensions(_Model):
    """Model extensions, all off by default. Off, each is exactly the baseline model."""

    servo_dead_time_s: NonNegativeFloat = Field(
        0.0, description="Dead time between the PID output and the servomotor [s]."
    )
    backlash_pu: NonNegativeFloat = Field(
        0.0, description="Linkage backlash between servomotor and wicket gates [pu stroke]."
    )
    elastic_water_column: ElasticWaterColumn | None = None
    surge_tank: SurgeTank | None = None
    tailwater_rise: TailwaterRise | None = None
    power_transducer_lag_s: NonNegativeFloat = Field(
        0.0, description="Extra first-order lag of the recorded and fed-back power [s]."
    )
    frequency_transducer_lag_s: NonNegativeFloat = Field(
        0.0, description="Extra first-order lag of the frequency signal into the governor [s]."
    )


# --------------------------------------------------------------------------- tests


class OperatingPoint(_Model):
    """Initial condition of a test: the power and/or the stroke, and the gross head."""

    power_mw: PositiveFloat | None = Field(None, description="Initial power P0 [MW].")
    stroke_pct: float | None = Field(
        None, ge=0, le=100, description="Initial servomotor stroke [%] (as stated in the plan)."
    )
    gross_head_m: PositiveFloat | None = Field(
        None, description="Gross head during the test [m]; the unit's if absent."
    )

    @model_validator(mode="after")
    def _check(self) -> OperatingPoint:
        if self.power_mw is None and self.stroke_pct is None:
            raise ValueError("got neither power_mw nor stroke_pct; expected power_mw [MW] "
                             "and/or stroke_pct [%]")
        return self


class FrequencyStep(_Model):
    kind: Literal["frequency_step"]
    amplitude_pu: float = Field(description="Step of injected frequency deviation [pu].")


class FrequencyRamp(_Model):
    kind: Literal["frequency_ramp"]
    rate_pu_per_s: float = Field(description="Slope of the injected frequency deviation [pu/s].")
    ramp_duration_s: PositiveFloat = Field(description="Duration of the ramp, then held [s].")


class FrequencySweep(_Model):
    kind: Literal["frequency_sweep"]
    start_hz: PositiveFloat = Field(0.01, description="Start frequency [Hz].")
    end_hz: PositiveFloat = Field(5.0, description="End frequency [Hz].")
    crest_pu: PositiveFloat = Field(description="Crest amplitude [pu frequency].")
    sweep_duration_s: PositiveFloat = Field(description="Duration of the sweep [s].")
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
    frequency_hz: PositiveFloat = Field(description="Frequency of the sinus [Hz].")
    crest_pu: PositiveFloat = Field(description="Crest amplitude [pu frequency].")
    sinus_duration_s: PositiveFloat | None = Field(
        None, description="How long the sinus lasts [s]; to the end of the record if absent."
    )


class GateRamp(_Model):
    kind: Literal["gate_ramp"]
    rate_pu_per_s: float = Field(description="Slope of the gate-control set point [pu/s].")
    ramp_duration_s: PositiveFloat = Field(description="Duration of the ramp, then held [s].")


class LoadStep(_Model):
    kind: Literal["load_step"]
    amplitude_pu: float = Field(description="Load step [pu of rated turbine power].")


class SignalFile(_Model):
    """A disturbance signal read from a file (CSV with a time column and a value column)."""

    kind: Literal["file"]
    target: Literal["frequency", "load", "gate"] = Field(
        description="What the signal drives: injected frequency, island load or gate set point."
    )
    path: str = Field(description="CSV file, relative to the plan's folder.")
    time_column: str = Field("time_s", description="Time column [s], from the disturbance.")
    value_column: str = Field(description="Value column [pu].")


Disturbance = Annotated[
    FrequencyStep | FrequencyRamp | FrequencySweep | Sinus | GateRamp | LoadStep | SignalFile,
    Field(discriminator="kind"),
]
OPEN_LOOP_KINDS = {"frequency_step", "frequency_ramp", "frequency_sweep", "sinus", "gate_ramp"}
CLOSED_LOOP_KINDS = {"load_step"}


class Panel(_Model):
    """Controller-panel values of the bench (section 6.1)."""

    delta_p0_mw: float = Field(0.0, description="Delta P0: change of load reference [MW].")
    delta_f0_pu: float = Field(0.0, description="Delta F0: frequency offset [pu].")


class Expectation(_Model):
    """An anticipated result: a checkable figure, or free text carried to the report.

    A checkable one names a metric computed on one signal and gives either ``expected`` with a
    ``tolerance``, or bounds ``min`` and/or ``max``.
    """

    text: str | None = Field(None, description="The anticipated result in words.")
    metric: str | None = Field(None, description="Name of the figure computed on the run.")
    signal: str | None = Field(None, description="Signal the metric is computed on.")
    expected: float | None = Field(None, description="Expected value, in the metric's unit.")
    tolerance: NonNegativeFloat | None = Field(None, description="Accepted |actual - expected|.")
    min: float | None = Field(None, description="Lowest accepted value.")
    max: float | None = Field(None, description="Highest accepted value.")

    @model_validator(mode="after")
    def _check(self) -> Expectation:
        if self.metric is None:
            if self.text is None:
                raise ValueError("got neither metric nor text; expected a metric to check or a text")
            if any(v is not None for v in (self.expected, self.tolerance, self.min, self.max)):
                raise ValueError("metric: missing; expected, tolerance, min and max need a metric")
            return self
        if self.signal is not None and self.signal not in SIGNALS:
            raise ValueError(
                f"signal: unknown signal {self.signal!r}; expected one of {', '.join(SIGNALS)}"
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

    name: str = Field(description="Channel name in the recording.")
    unit: ChannelUnit = Field("pu", description="Unit of the channel as recorded.")
    scale: float = Field(1.0, description="Multiplier applied before the unit conversion.")
    offset: float = Field(0.0, description="Added after scaling, before the unit conversion.")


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

    number: int = Field(ge=1, description="Test number (#N).")
    title: str = Field(description="Short description.")
    mode: Literal["open_loop", "closed_loop"] = Field(description="Open loop or closed loop.")
    feedback: Feedback | None = Field(
        None, description="Droop feedback for this test; the governor's if absent."
    )
    operating_point: OperatingPoint
    disturbance: Disturbance
    start_s: NonNegativeFloat = Field(10.0, description="Disturbance start in the record [s].")
    duration_s: PositiveFloat = Field(description="Record length [s].")
    pss: bool = Field(False, description="PSS emulation on (closed loop only).")
    panel: Panel = Field(default_factory=Panel)
    governor: GovernorOverride | None = Field(None, description="Settings changed for this test.")
    anticipated: list[Expectation] = Field(default_factory=list)
    recording: Recording | None = None
    day: int | None = Field(None, ge=1, description="Test day; planned in order if absent.")
    setup_min: NonNegativeFloat = Field(15.0, description="Set-up time before the test [min].")
    filter_order: int = Field(5, ge=1, le=10, description="Order of the Butterworth low-pass "
                              "of the figures and slow comparisons (the methodology's 5).")
    filter_cutoff_hz: PositiveFloat = Field(0.5, description="Cut-off of that filter [Hz] "
                                            "(the methodology's 0.5 Hz).")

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
        return self


class SteadyState(_Model):
    """Steady-state monitoring (section 6.2): the operating points to visit."""

    strokes_pct: list[Annotated[float, Field(ge=0, le=100)]] = Field(
        default_factory=list, description="Strokes to visit [%]."
    )
    powers_mw: list[PositiveFloat] = Field(default_factory=list, description="Powers to visit [MW].")
    gross_head_m: PositiveFloat | None = Field(None, description="Gross head; the unit's if absent.")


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
    tests: list[Test] = Field(min_length=1, description="The numbered tests (section 6).")

    @model_validator(mode="after")
    def _check(self) -> Plan:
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
        ewc = self.extensions.elastic_water_column
        if ewc is not None:
            seg_s = ewc.wave_travel_time_s / ewc.segments
            if seg_s < 5 * self.simulation.step_s:
                raise ValueError(
                    f"extensions.elastic_water_column.segments: {ewc.segments} segments of "
                    f"{seg_s:.4g} s travel time each are too fine for simulation.step_s "
                    f"{self.simulation.step_s:g} s; expected a segment's travel time of at least "
                    f"5 steps ({5 * self.simulation.step_s:g} s): fewer segments or a smaller step_s"
                )
        return self

    def test(self, number: int) -> Test:
        """The test numbered ``number``."""
        for t in self.tests:
            if t.number == number:
                return t
        raise KeyError(f"no test #{number} in the plan (tests: {[t.number for t in self.tests]})")
