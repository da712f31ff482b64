"""The validation's results as records: what ``validation.json`` holds
(:class:`Validation`), written by :func:`~campaign.validation.validate.validate_run` and read
by the report and the command line through :mod:`campaign.results_io`.

Two normalised errors are kept, under names that say which:

* ``change_nrmse`` (:class:`ChangeNrmse`), the diagnosis' and the calibration's: the
  root-mean-square of the simulated less the measured *changes* from their pre-disturbance
  levels (the transducers' offsets removed), decimated to 10 Hz, over the measured range
  after the disturbance (:func:`campaign.validation.fit.residuals`), on the plan's model
  and on the extended one;
* ``trace_nrmse`` (:class:`SignalComparisonRecord`), the comparison's: the RMS of the
  simulated less the measured *traces* as they are, offsets included, at every sample after
  the disturbance, over the same range (:func:`campaign.validation.compare.nrmse`).

Both were called ``nrmse`` in the validations written before; those files read too.
"""

from __future__ import annotations

from pydantic import AliasChoices, Field

from ..analysis.records import Figures, Number
from ..results_io import Record


class Cause(Record):
    """A cause the diagnosis found: a hypothesis kept, its fitted parameters with their
    uncertainties (one standard deviation), the evidence in the tests and its signature."""

    name: str
    parameters: dict[str, Number] = {}
    uncertainty: dict[str, Number] = {}
    estimate: dict[str, Number] = {}
    """The parameters once the modelling conventions the data support are accounted for:
    the estimates of the unit's own values, which ``uncertainty`` is of (``parameters`` are
    the extended model's, fitted within the plan's conventions); the parameters themselves
    in a validation written before."""
    evidence: str = ""
    signature: str = ""


class ChangeNrmse(Record):
    """The NRMSE of the changes (see the module) of one test and signal: of the plan's model
    and of the extended model (equal when no cause was found)."""

    baseline: Number
    extended: Number


class Trial(Record):
    """A hypothesis tried in a round of the selection (``ranking``): the information
    criterion's change, the share of the misfit beyond the noise it removes on the signals it
    changes, the leave-one-test-out score (``"wins/tests"``), whether it was kept and, if
    not, why (``reasons``), its fitted values, each identifying test's own estimate of them
    (``per_test``: parameter -> test -> value) and their correlations with the causes
    selected before it, refitted with it."""

    name: str
    round: int
    delta_bic: Number
    residual_share_removed: Number
    cross_validation: str
    kept: bool
    parameters: dict[str, Number] = {}
    uncertainty: dict[str, Number] = {}
    reasons: list[str] = []
    per_test: dict[str, dict[int, Number]] = {}
    correlation: dict[str, Number] = {}
    significance: Number = None
    """The largest distance of a parameter from its neutral value, in honest uncertainties
    (None when the trial stopped before)."""
    effect_share: Number = None
    """Its largest change of a judged figure, as a share of that figure's tolerance."""
    conventions: dict[str, dict[str, Number]] = {}
    """Its parameters refitted with each modelling convention moved by one standard
    deviation."""
    convention_amounts: dict[str, Number] = {}
    """The conventions' amounts the data support with it, in standard deviations."""
    corrected: dict[str, Number] = {}
    """Its parameters with those conventions in the model."""


class Judgement(Record):
    """One test's signal against its tolerance
    (:class:`~campaign.validation.tolerance.SignalJudgement`): the windowed errors as shares
    of the measured change, when the largest was [s after the disturbance], the initial
    levels' difference [pu], whether it is within the tolerance and what failed."""

    transient_mae: Number = None
    steady_me: Number = None
    max_error: Number = None
    max_error_time_s: Number = None
    initial_pu: Number = None
    within: bool = True
    failed: list[str] = []


class Judgements(Record):
    """A test's signal judged on the plan's model (``baseline``) and the extended model."""

    baseline: Judgement
    extended: Judgement


class Remainder(Record):
    """What the extended model still misses beyond its tolerance, in one test's signal."""

    test: int
    signal: str
    failed: list[str] = []
    transient_mae: Number = None
    max_error: Number = None
    max_error_time_s: Number = None
    initial_pu: Number = None


class Misfit(Record):
    """A test signal the final model misses beyond the noise: its residual's RMS over the
    noise's, and its largest judged figure as a share of that figure's tolerance."""

    test: int
    signal: str
    noise_ratio: Number
    tolerance_share: Number = None
    figure: str = ""


class Cost(Record):
    """The stacked residual's cost: of the plan's model, the extended model, and the cost
    the measurement noise alone would leave."""

    baseline: Number
    extended: Number
    noise: Number


class Calibration(Record):
    """The plan's uncertain parameters fitted over the tests: the plan's values, the fitted
    ones, their uncertainties, and the warnings for those no test identifies."""

    plan: dict[str, Number] = {}
    fitted: dict[str, Number] = {}
    uncertainty: dict[str, Number] = {}
    warnings: list[str] = []
    guesses: dict[str, str | None] = {}
    """The plan's guesses (``section.key``) -> the calibrated parameter that fits each, or
    None where the validation fits no such value."""


class WindowErrorsRecord(Record):
    """IEC 61400-27-2 errors of one window
    (:class:`~campaign.validation.compare.WindowErrors`), in units of the measured step."""

    mean_error: Number
    mean_absolute_error: Number
    max_error: Number


class SignalComparisonRecord(Record):
    """One signal of one test, measured against a model
    (:class:`~campaign.validation.compare.SignalComparison`): the NRMSE of the traces (see
    the module), the windowed errors by window (``pre``, ``transient``, ``steady``), the
    largest error and when, the lag [s] and the steady-state error [signal unit]."""

    trace_nrmse: Number = Field(validation_alias=AliasChoices("trace_nrmse", "nrmse"))
    iec: dict[str, WindowErrorsRecord] = {}
    largest_error: Number = None
    largest_error_time_s: Number = None
    lag_s: Number = None
    steady_state_error: Number = None


class ModelComparisons(Record):
    """A test's signals compared with the plan's model (``baseline``), the extended model
    and the classical model, by signal."""

    baseline: dict[str, SignalComparisonRecord] = {}
    extended: dict[str, SignalComparisonRecord] = {}
    classical: dict[str, SignalComparisonRecord] = {}


class ModelFigures(Record):
    """A test's figures on the record (``measured``) and on the plan model's replay
    (``baseline``)."""

    measured: Figures = Figures()
    baseline: Figures = Figures()


class IdentifiedRecord(Record):
    """A figure the records identify (:class:`~campaign.validation.operating.Identified`):
    measured (``value`` +/- ``std``), on the plan's and the extended model's replays, its
    unit, what it was computed on, and why it is not identified (``note``)."""

    name: str
    words: str = ""
    unit: str = ""
    value: Number = None
    std: Number = None
    plan: Number = None
    extended: Number = None
    basis: str = ""
    note: str = ""


class Validation(Record):
    """``validation.json``: the run validated and when, the tests used, the verdict
    (``extended``, ``adequate`` or ``unexplained``), the causes, the NRMSE of the changes by
    test and signal with its definition and the gain of the extended model, the findings and
    warnings, the hypotheses tried, the costs, the calibration, the comparisons and the
    figures by test; the tolerance, each test's and signal's judgement against it and the
    remainder; what it replaced, the reports it made stale, and (returned, not written) the
    extended plan written.

    Tests are by number. ``change_nrmse`` and ``change_nrmse_definition`` read under their
    earlier names ``nrmse`` and ``nrmse_definition`` too.
    """

    run: str = ""
    created: str = ""
    tests: list[int] = []
    verdict: str = ""
    causes: list[Cause] = []
    change_nrmse: dict[int, dict[str, ChangeNrmse]] = Field(
        {}, validation_alias=AliasChoices("change_nrmse", "nrmse"))
    change_nrmse_definition: str = Field(
        "", validation_alias=AliasChoices("change_nrmse_definition", "nrmse_definition"))
    gain: dict[int, dict[str, Number]] = {}
    """The plan model's change NRMSE less the extended model's, by test and signal."""
    findings: list[str] = []
    warnings: list[str] = []
    ranking: list[Trial] = []
    tolerance: dict = {}
    """The plan's ``validation`` section the models were judged against."""
    judgement: dict[int, dict[str, Judgements]] = {}
    remainder: list[Remainder] = []
    misfit: list[Misfit] = []
    """What the final model misses beyond the noise, by test signal, the largest first."""
    cost: Cost | None = None
    calibration: Calibration | None = None
    comparison: dict[int, ModelComparisons] = {}
    figures: dict[int, ModelFigures] = {}
    identified: list[IdentifiedRecord] = []
    """What the operating records identify, measured alike on the records and the models
    (:mod:`campaign.validation.operating`)."""
    replaced: str | None = None
    stale_reports: list[str] = []
    extended_plan: str | None = None
