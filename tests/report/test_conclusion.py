"""The closing chapters: the summary of every anticipated result, the drafted recommendations
and conclusion, and the engineer's text in their place once written."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from campaign.report.chapters.conclusion import (
    anticipated_summary,
    closing_chapters,
    draft_sections,
    unidentified_parameters,
)
from campaign.report.discussion import (
    CONCLUSION_STUB,
    DRAFT_STUBS,
    RECOMMENDATIONS_STUB,
    Discussion,
    is_stub,
)
from campaign.results_io import from_json
from campaign.run_folder import open_run
from campaign.validation.records import Validation


def flat(text: str) -> str:
    return " ".join(text.split())


def synthetic_validation(verdict="extended", **more) -> Validation:
    return from_json(Validation, {**more,
        "run": "bench", "tests": [1, 4], "verdict": verdict,
        "causes": [{"name": "servo_dead_time", "parameters": {"dead_time_s": 0.3004},
                    "uncertainty": {"dead_time_s": 0.0016}}],
        "judgement": {"1": {"gate": {
            "baseline": {"within": False, "transient_mae": 0.2, "steady_me": 0.01,
                         "max_error": 0.4, "failed": ["transient"]},
            "extended": {"within": True, "transient_mae": 0.02, "steady_me": 0.01,
                         "max_error": 0.05, "failed": []}}}},
        "calibration": {"plan": {"kp": 2.0, "ki_per_s": 0.4},
                        "fitted": {"kp": 2.2, "ki_per_s": 0.4003},
                        "uncertainty": {"kp": 0.01, "ki_per_s": 0.001}},
        "warnings": ["closing_rate_pu_per_s: the tests used (#1, #4) do not identify it; a "
                     "large positive frequency step would identify it",
                     "Test #4: something else entirely"],
    })


def test_every_anticipated_result_is_in_the_summary(trimmed_run):
    run = open_run(trimmed_run)
    results = json.loads((trimmed_run / "results.json").read_text())
    expected = [(int(n), e["verdict"]) for n, r in results["tests"].items()
                for e in r["expectations"]]
    summary = anticipated_summary(run)
    assert [(r["test"], r["verdict"]) for r in summary] == expected
    assert len(summary) >= 8


def test_a_simulated_run_drafts_both_chapters_and_says_it_validates_nothing(trimmed_run):
    run = open_run(trimmed_run)
    chapters = closing_chapters(run, Discussion(Path("discussion.md")), None)
    assert chapters["recommendations_draft"] and chapters["conclusion_draft"]
    rec = flat(chapters["drafts"].recommendations)
    assert "Kp = 2, Ki = 0.4 1/s, Kd = 0.3 s" in rec
    assert "permanent droop 5 % on the gate feedback" in rec
    assert "This run simulates the plan's model: it validates nothing" in rec
    conclusion = flat(chapters["drafts"].conclusion)
    n = len(chapters["summary"])
    assert f"Of the {n} anticipated results" in conclusion
    assert "from the simulator" in conclusion
    assert "Write your" not in str(chapters["recommendations"]) + str(chapters["conclusion"])


def test_an_extended_model_is_handed_over_with_its_causes_and_the_calibration(trimmed_run):
    run = open_run(trimmed_run)
    summary = anticipated_summary(run)
    rec = flat(draft_sections(run, summary, synthetic_validation()).recommendations)
    assert "Hand over the plan's model extended with servo_dead_time (dead_time_s = 0.3004 ± " \
           "0.0016)" in rec
    assert "1 of 1 test signals" in rec and "against 0 for the plan's model" in rec
    # kp moved 10 % and 20 standard deviations; ki 0.08 %: only kp is recommended
    assert "The calibration moves `kp` from 2 to 2.2" in rec
    assert "`ki_per_s` from" not in rec
    assert ("`closing_rate_pu_per_s`: not identified by Tests #1, #4; a large positive "
            "frequency step would identify it.") in rec


def test_an_unexplained_validation_hands_no_model_over(trimmed_run):
    run = open_run(trimmed_run)
    v = synthetic_validation("unexplained", remainder=[
        {"test": 1, "signal": "gate", "failed": ["transient"], "max_error_time_s": 12.0}])
    rec = flat(draft_sections(run, anticipated_summary(run), v).recommendations)
    assert "No model can be handed over yet" in rec and "Test #1 gate (transient)" in rec


def test_a_failed_result_puts_the_settings_under_review(trimmed_run):
    run = open_run(trimmed_run)
    summary = anticipated_summary(run)
    closed = next(r for r in summary if run.plan.test(r["test"]).mode == "closed_loop")
    failed = {**closed, "verdict": "fail", "actual": "0.9"}
    rec = flat(draft_sections(run, [failed], None).recommendations)
    assert "Review these settings before keeping them" in rec
    assert f"Test #{failed['test']}:" in rec and "0.9" in rec
    rec_ok = flat(draft_sections(run, [closed], None).recommendations)
    assert "The results support keeping the settings" in rec_ok
    assert re.search(r"lowest frequency deviation -?\d+(\.\d+)? Hz", rec_ok)


@pytest.mark.parametrize("section", ["recommendations", "conclusion"])
def test_a_section_is_the_draft_while_it_holds_a_stub_or_nothing(section):
    for stub in DRAFT_STUBS[section]:
        assert is_stub(section, stub)
        assert is_stub(section, "\n  " + stub.replace(" ", "\n") + "\n\n")  # reflowed
    assert is_stub(section, "")
    assert not is_stub(section, "Keep Kp = 2.\n")
    assert not is_stub(section, (RECOMMENDATIONS_STUB if section == "recommendations"
                                 else CONCLUSION_STUB) + "\nMy own words.\n")


def test_the_warnings_that_are_not_about_identification_are_left_out():
    assert unidentified_parameters(synthetic_validation()) == [
        ("closing_rate_pu_per_s", "#1, #4", "a large positive frequency step")]
    assert unidentified_parameters(None) == []
