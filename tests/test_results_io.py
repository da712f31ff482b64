"""The result records and their JSON (campaign.results_io): a figure not given is absent, one
not computed is null, both None in the record; a record reads back as it was written; the
records have the analysis' fields; the validations written before the NRMSE rename read."""

from dataclasses import fields

import numpy as np
import pytest

from campaign.analysis import frequency, step
from campaign.analysis.records import (
    DroopRecord,
    Figures,
    Judgement,
    LevelsRecord,
    RunResults,
    SinusRecord,
    StepRecord,
    SweepRecord,
    TestResult,
    WaterHammerRecord,
)
from campaign.analysis.results import analyse_test
from campaign.results_io import RecordError, dumps, from_json, to_json
from campaign.validation import compare
from campaign.validation.records import (
    SignalComparisonRecord,
    Validation,
    WindowErrorsRecord,
)


@pytest.mark.parametrize("record, dataclass", [
    (LevelsRecord, step.Levels), (StepRecord, step.StepFigures),
    (WaterHammerRecord, step.WaterHammer), (DroopRecord, step.DroopCheck),
    (SweepRecord, frequency.FrequencyResponse), (SinusRecord, frequency.Response),
    (SignalComparisonRecord, compare.SignalComparison),
    (WindowErrorsRecord, compare.WindowErrors),
])
def test_a_record_has_the_fields_of_its_dataclass(record, dataclass):
    # a figure added to the analysis' dataclass and not to its record would be dropped
    assert list(record.model_fields) == [f.name for f in fields(dataclass)]


def test_absent_is_not_written_and_not_computed_is_null():
    nan = float("nan")
    figures = Figures.model_validate({
        "levels": {"gate": step.Levels(np.float64(0.5), 0.6, 0.0)},
        "step": {"gate": step.StepFigures(0.5, 0.6, 0.1, 0.2, nan, 0.0, np.inf, 0.61, 3.0)},
        "resonance_hz": nan, "stop_time_s": None, "stable": np.bool_(True)})
    assert figures.step["gate"].rise_time_s is None  # NaN in the analysis
    assert figures.step["gate"].settling_time_s is None  # inf too
    assert figures.resonance_hz is None and figures.sweep is None
    assert to_json(figures) == {
        "levels": {"gate": {"initial": 0.5, "final": 0.6, "noise_std": 0.0}},
        "step": {"gate": {"initial": 0.5, "final": 0.6, "change": 0.1, "dead_time_s": 0.2,
                          "rise_time_s": None, "overshoot_pct": 0.0, "settling_time_s": None,
                          "peak": 0.61, "peak_time_s": 3.0, "response": "level",
                          "peak_deviation": None, "peak_deviation_time_s": None,
                          "settled": None}},
        "resonance_hz": None, "stop_time_s": None, "stable": True}
    again = from_json(Figures, to_json(figures))
    assert again == figures and to_json(again) == to_json(figures)
    assert type(to_json(figures)["levels"]["gate"]["initial"]) is float  # not numpy's


def test_figures_of_one_signal():
    figures = Figures(step={"gate": StepRecord(initial=0.5, final=0.6, change=0.1,
                                               dead_time_s=0.2, rise_time_s=None,
                                               overshoot_pct=0.0, settling_time_s=1.0,
                                               peak=0.6, peak_time_s=2.0)},
                      levels={"gate": LevelsRecord(initial=0.5, final=0.6, noise_std=0.0)})
    assert figures.of("step", "gate", "dead_time_s") == 0.2
    assert figures.of("step", "TU_pelec", "dead_time_s") is None
    assert figures.of("sinus", "gate", "gain") is None  # not a sinus test
    assert figures.initial("gate") == 0.5 and figures.initial("head") is None


@pytest.fixture(scope="module")
def analysed(example_plan):
    """Test #1 of the example analysed on a first-order response of every signal."""
    plan = example_plan
    test = plan.test(1)
    t = np.arange(0.0, 60.0, 0.01)
    rise = np.where(t >= test.start_s, 1.0 - np.exp(-(t - test.start_s) / 2.0), 0.0)
    signals = {"freq_dev": -0.005 * (t >= test.start_s), "pid_out": 0.7 + 0.1 * rise,
               "gate": 0.7 + 0.1 * rise, "TU_pelec": 0.79 + 0.1 * rise}
    return analyse_test(plan, test, t, signals)


def test_a_test_result_reads_back_as_it_was_written(analysed):
    data = to_json(analysed)
    assert list(data) == ["number", "kind", "mode", "start_s", "figures", "expectations",
                          "observations"]
    assert "sweep" not in data["figures"] and "step" in data["figures"]
    again = from_json(TestResult, data)
    assert to_json(again) == data
    results = RunResults(source="sim", tests={1: analysed})
    assert list(to_json(results)["tests"]) == ["1"]
    assert to_json(from_json(RunResults, to_json(results))) == to_json(results)
    assert dumps(results).endswith("}\n")


def test_a_judgement_keeps_the_keys_of_its_verdict(analysed):
    rows = to_json(analysed)["expectations"]
    judged = [r for r in rows if r["verdict"] in ("pass", "fail")]
    assert judged and all(list(r)[-3:] == ["unit", "actual", "verdict"] for r in judged)
    e = analysed.expectations[0]
    assert e["verdict"] == e.verdict  # also read by key, as the dict it was
    with pytest.raises(KeyError):
        e["no such key"]


def test_a_malformed_record_names_the_key():
    with pytest.raises(RecordError, match=r"^figures\.step: Input should be a valid dictionary"):
        from_json(TestResult, {"number": 1, "kind": "sinus", "mode": "open_loop",
                               "start_s": 10.0, "figures": {"step": 3}})
    with pytest.raises(RecordError, match=r"^verdict: Field required"):
        from_json(Judgement, {"metric": "stable"})


def test_a_validation_written_before_the_rename_reads():
    comparison = {"nrmse": 0.02, "iec": {}, "largest_error": 0.01,
                  "largest_error_time_s": 12.0, "lag_s": 0.0, "steady_state_error": 0.001}
    earlier = {"verdict": "adequate", "tests": [1],
               "nrmse": {"1": {"gate": {"baseline": 0.03, "extended": 0.03}}},
               "nrmse_definition": "RMS of the changes",
               "comparison": {"1": {"baseline": {"gate": comparison}}}}
    v = from_json(Validation, earlier)
    assert v.change_nrmse[1]["gate"].baseline == 0.03
    assert v.change_nrmse_definition == "RMS of the changes"
    assert v.comparison[1].baseline["gate"].trace_nrmse == 0.02
    data = to_json(v)  # written under the new names only
    assert "nrmse" not in data and data["change_nrmse"] == {
        "1": {"gate": {"baseline": 0.03, "extended": 0.03}}}
    assert data["comparison"]["1"]["baseline"]["gate"]["trace_nrmse"] == 0.02
    assert "nrmse" not in data["comparison"]["1"]["baseline"]["gate"]


def test_numbers_are_written_to_nine_significant_digits_and_noise_as_zero():
    # 74.99999999999994 (a sum of floats) is 75 in the file; -4.3e-16 is float noise: 0
    figures = Figures(levels={"gate": LevelsRecord(initial=74.99999999999994,
                                                   final=-4.311366e-16, noise_std=0.0123456789123)})
    written = to_json(figures)["levels"]["gate"]
    assert written == {"initial": 75.0, "final": 0.0, "noise_std": 0.0123456789}
    assert "74.99999" not in dumps(figures) and "e-16" not in dumps(figures)
    assert figures.levels["gate"].initial == 74.99999999999994  # in memory, every digit
    # the validation's records keep every digit: a written plan repeats their fitted values
    assert not Validation.round_on_write and TestResult.round_on_write
