"""The analysis' results as records: what :func:`~campaign.analysis.results.analyse_test`
returns, what ``results.json`` holds, and what the report and the command line read.

A run's results (:class:`RunResults`) hold each test's (:class:`TestResult`): its
:class:`Figures` by family, the verdicts of its anticipated results (:class:`Judgement`) and
the analysis' observations. The records of one figure (:class:`StepRecord`,
:class:`WaterHammerRecord`...) have the fields of the analysis' dataclass of the same name
in :mod:`~campaign.analysis.step` and :mod:`~campaign.analysis.frequency`, and None where
the dataclass has NaN (not computed). Written and read by :mod:`campaign.results_io`: a
figure absent from a test's :class:`Figures` (its kind or its signals do not give it) is
None, and absent from the file.
"""

from __future__ import annotations

from pydantic import field_validator

from ..results_io import Record

Number = float | None
"""A figure, None where it could not be computed (NaN in the analysis)."""


# ----------------------------------------------------------------- one figure


class LevelsRecord(Record):
    """A signal's levels (:class:`~campaign.analysis.step.Levels`) [signal unit]."""

    initial: Number
    final: Number
    noise_std: Number


class StepRecord(Record):
    """A step response's figures (:class:`~campaign.analysis.step.StepFigures`)."""

    initial: Number
    final: Number
    change: Number
    dead_time_s: Number
    rise_time_s: Number
    overshoot_pct: Number
    settling_time_s: Number
    peak: Number
    peak_time_s: Number
    response: str | None = None
    """``level``, ``excursion`` or ``none`` (None in a file written before it was kept)."""
    peak_deviation: Number = None
    """The largest departure from the initial level, signed: an excursion's nadir."""
    peak_deviation_time_s: Number = None
    settled: bool | None = None
    """False: not settled within the record (``settling_time_s`` is None)."""


class WaterHammerRecord(Record):
    """The power's initial move against the gate
    (:class:`~campaign.analysis.step.WaterHammer`)."""

    depth_pu: Number
    depth_pct_of_change: Number
    time_to_extreme_s: Number
    duration_s: Number


class DroopRecord(Record):
    """The steady-state droop check (:class:`~campaign.analysis.step.DroopCheck`) [pu]."""

    delta_freq_pu: Number
    delta_feedback_pu: Number
    measured_droop_pu: Number
    setting_pu: Number


class SweepRecord(Record):
    """A measured frequency response (:class:`~campaign.analysis.frequency.FrequencyResponse`):
    frequency [Hz], gain [pu/pu], phase [deg] and coherence at each point."""

    f_hz: list[Number]
    gain: list[Number]
    phase_deg: list[Number]
    coherence: list[Number]


class SinusRecord(Record):
    """The response at one frequency (:class:`~campaign.analysis.frequency.Response`)."""

    frequency_hz: Number
    gain: Number
    phase_deg: Number
    quality: Number


# ----------------------------------------------------------------- a test


class Figures(Record):
    """A test's figures, by family (:data:`~campaign.analysis.scope.families`), in the order
    the analysis computes them. A field is None when the test's kind or its signals do not
    give it (and absent from the file), or when it could not be computed (``null``).

    Dicts are by signal name (``gate``, ``TU_pelec``...).
    """

    round_on_write = True  # results.json: 9 significant digits (results_io.rounded)

    levels: dict[str, LevelsRecord] = {}
    """Every signal's levels before the disturbance and at the end [signal unit]."""
    # the step family (frequency steps and ramps, gate ramps, load steps, file disturbances)
    step: dict[str, StepRecord] | None = None
    pid_immediate_jump_pu: Number = None
    """The PID output's jump at the disturbance [pu]."""
    pid_rate_per_s: Number = None
    """The PID output's rate of change 0.5-5 s after the disturbance [pu/s]."""
    gate_max_rate_pu_per_s: Number = None
    """The gate's largest speed [pu/s] (signed)."""
    gate_delay_after_pid_s: Number = None
    """The gate's dead time less the PID output's [s], never negative (None when the gate
    moves first, and in a gate-control ramp, where the gate is driven)."""
    water_hammer: dict[str, WaterHammerRecord] | None = None
    """By power signal (``TU_pelec``, ``TU_pmec``, ``pmec``)."""
    power_delay_after_gate_s: Number = None
    """A gate-control ramp's delay between the gate and the power: from the gate's reaching
    half its change to the power's [s]."""
    droop: DroopRecord | None = None
    # the closed loop family
    freq_min_pu: Number = None
    freq_max_pu: Number = None
    freq_final_pu: Number = None
    stable: bool | None = None
    """Whether the island's frequency settled (and the disturbance was not stopped)."""
    stop_time_s: Number = None
    """When the disturbance was stopped at a frequency limit [s]; None if it was not."""
    # the sweep family
    sweep: dict[str, SweepRecord] | None = None
    """Responses against the frequency error ``-freq_dev``."""
    phase_inversions_hz: dict[str, list[Number]] | None = None
    resonance_hz: Number = None
    """The electric power's resonance [Hz]."""
    # the sinus family
    sinus: dict[str, SinusRecord] | None = None
    """Responses against the frequency error ``-freq_dev``."""

    def of(self, family: str, signal: str | None, name: str):
        """One signal's figure of a family by signal: ``of("step", "gate", "dead_time_s")``,
        ``of("sinus", "TU_pelec", "gain")``; None if the test has none."""
        record = (getattr(self, family) or {}).get(signal)
        return getattr(record, name) if record is not None else None

    def initial(self, signal: str) -> float | None:
        """The signal's level before the disturbance [signal unit] (None if not recorded)."""
        return self.of("levels", signal, "initial")


class Judgement(Record):
    """An anticipated result of the plan (its fields: text, metric, signal, expected,
    tolerance, min, max, frequency_hz) and its verdict on the test.

    ``verdict`` is ``pass``, ``fail``, ``not judged`` (free text) or ``not computed``
    (``reason`` says why in both); ``actual`` is the metric's value [``unit``].

    A judgement also reads by key, as the JSON object it is written as
    (``judgement["verdict"]``), for the callers that took it as one.
    """

    text: str | None = None
    metric: str | None = None
    signal: str | None = None
    expected: Number = None
    tolerance: Number = None
    min: Number = None
    max: Number = None
    frequency_hz: Number = None
    unit: str | None = None
    actual: Number = None
    verdict: str
    reason: str | None = None

    def __getitem__(self, key: str):
        if key not in type(self).model_fields:
            raise KeyError(key)
        return getattr(self, key)


class TestResult(Record):
    """One test's actual results: its figures, the verdicts of its anticipated results and
    the analysis' observations (sentences for the report's discussion)."""

    round_on_write = True  # results.json: 9 significant digits (results_io.rounded)

    __test__ = False  # not a pytest class

    number: int
    kind: str
    mode: str
    start_s: float
    figures: Figures = Figures()
    expectations: list[Judgement] = []
    observations: list[str] = []

    @field_validator("figures", "expectations", "observations", mode="before")
    @classmethod
    def _null_is_none(cls, value, info):
        # a file whose figures, expectations or observations are null reads as none of them
        return cls.model_fields[info.field_name].default if value is None else value


# ----------------------------------------------------------------- the run


class PolynomialRecord(Record):
    """A polynomial fit (:class:`~campaign.analysis.characteristics.PolynomialFit`): its
    coefficients, highest power first, and its residuals [pu]."""

    coefficients: list[Number]
    rms_residual: Number
    residuals: list[Number]


class CharacteristicFitsRecord(Record):
    """Equations 8-10 refitted (per unit, rated head)."""

    flow_vs_stroke: PolynomialRecord
    power_vs_flow: PolynomialRecord
    power_vs_stroke: PolynomialRecord


class CurvesRecord(Record):
    """Flow and power at the characteristics' strokes [pu]."""

    flow_pu: list[Number]
    power_pu: list[Number]


class ClassicalRecord(Record):
    """The classical theory's no-load flow, and its flow and power at the strokes [pu]."""

    no_load_flow_pu: Number
    flow_pu: list[Number]
    power_pu: list[Number]


class Characteristics(Record):
    """The steady-state characteristics of the run's plan
    (:func:`~campaign.analysis.characteristics.characteristics_summary`): the points, their
    fits (None with fewer than 4 points, ``note`` says so), the plan's curves and the
    classical theory at the same strokes [pu]."""

    source: str
    stroke_pu: list[Number]
    flow_pu: list[Number]
    power_pu: list[Number]
    fits: CharacteristicFitsRecord | None = None
    note: str | None = None
    plan: CurvesRecord | None = None
    classical: ClassicalRecord | None = None


class RunResults(Record):
    """``results.json``: where the traces came from (``sim`` or ``bench``), each test's
    results by number, and the plan's characteristics."""

    round_on_write = True  # results.json: 9 significant digits (results_io.rounded)

    source: str
    tests: dict[int, TestResult]
    characteristics: Characteristics | None = None
