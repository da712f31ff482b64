"""The test procedures: one file per kind of disturbance, and what is derived from them."""

import subprocess
import sys
import typing

import numpy as np
import pytest

from campaign import procedures
from campaign.analysis.scope import METRIC_SCOPE
from campaign.plan import schema
from campaign.procedures import BY_KIND, DRIVES, PROCEDURES, families, procedure
from campaign.simulator.disturbances import KIND_CODES, disturbance_signal

KINDS = ("frequency_step", "frequency_ramp", "frequency_sweep", "sinus", "gate_ramp",
         "load_step", "file", "playback")


def _examples(plan):
    """Every kind and target: the example's tests and a file test per target."""
    tests = list(plan.tests)
    files = {"frequency": (1, "open_loop"), "gate": (12, "open_loop"), "load": (4, "closed_loop")}
    for target, (number, mode) in files.items():
        d = schema.SignalFile(kind="file", target=target, path="x.csv", value_column="v")
        tests.append(plan.test(number).model_copy(update={"disturbance": d, "mode": mode}))
    for target in ("gate", "frequency"):
        d = procedures.BY_KIND["playback"].schema(kind="playback", target=target)
        tests.append(plan.test(1).model_copy(update={"disturbance": d}))
    return tests


def test_one_file_per_kind_in_the_plans_order():
    assert tuple(p.kind for p in PROCEDURES) == KINDS
    for p in PROCEDURES:
        assert p.schema.__module__ == f"campaign.procedures.{p.kind}"
        assert typing.get_args(p.schema.model_fields["kind"].annotation) == (p.kind,)
    union = typing.get_args(typing.get_args(schema.Disturbance)[0])
    assert union == tuple(p.schema for p in PROCEDURES)
    assert schema.FrequencyStep is BY_KIND["frequency_step"].schema


def test_the_loop_kinds_are_the_drives_modes():
    assert schema.OPEN_LOOP_KINDS == {"frequency_step", "frequency_ramp", "frequency_sweep",
                                      "sinus", "gate_ramp"}
    assert schema.CLOSED_LOOP_KINDS == {"load_step"}
    assert BY_KIND["file"].mode is None


def test_each_code_gives_its_kinds_waveform():
    cases = {
        "frequency_step": (schema.FrequencyStep(kind="frequency_step", amplitude_pu=0.01), 0.01),
        "load_step": (schema.LoadStep(kind="load_step", amplitude_pu=-0.05), -0.05),
        "frequency_ramp": (schema.FrequencyRamp(kind="frequency_ramp", rate_pu_per_s=0.001,
                                                ramp_duration_s=1.0), 0.001),
        "gate_ramp": (schema.GateRamp(kind="gate_ramp", rate_pu_per_s=0.02,
                                      ramp_duration_s=1.0), 0.02),
    }
    for kind, (d, at_two_s) in cases.items():
        assert KIND_CODES[kind] == BY_KIND[kind].code
        assert disturbance_signal(d, np.array([-1.0, 2.0]), 0.0).tolist() == [0.0, at_two_s]
    assert [KIND_CODES[k] for k in KINDS[:-2]] == [1, 2, 3, 4, 5, 6]
    for k in ("file", "playback"):  # their samples come with the simulation
        assert k not in KIND_CODES and BY_KIND[k].pack is None


def test_what_each_drives_and_what_replays_it(example_plan):
    got = {}
    for test in _examples(example_plan):
        d = test.disturbance
        key = d.kind if d.kind not in ("file", "playback") else f"{d.kind}:{d.target}"
        p = procedure(d)
        got[key] = (p.drive(d).name, p.drive(d).injected, p.replayed_by(d))
    R = procedures.Replay
    assert got == {
        "frequency_step": ("frequency", "freq_dev", R("freq_dev")),
        "frequency_ramp": ("frequency", "freq_dev", R("freq_dev")),
        "frequency_sweep": ("frequency", "freq_dev", R("freq_dev")),
        "sinus": ("frequency", "freq_dev", R("freq_dev")),
        "gate_ramp": ("gate", "gate", R("gate", stroke=True)),
        "load_step": ("load", "Sim_pelec", R("Sim_pelec")),
        "file:frequency": ("frequency", "freq_dev", R("freq_dev")),
        # a file on the gate is replayed from the recorded stroke, as a gate ramp is
        "file:gate": ("gate", "gate", R("gate", stroke=True)),
        "file:load": ("load", "Sim_pelec", R("Sim_pelec")),
        "playback:gate": ("gate", "gate", R("gate", stroke=True)),
        "playback:frequency": ("frequency", "freq_dev", R("freq_dev")),
    }
    assert [DRIVES[k].kernel_mode for k in ("frequency", "gate", "load")] == [0, 1, 2]


def test_the_two_step_facts_are_declared_and_differ_for_a_file_only():
    analysed = {p.kind for p in PROCEDURES if "step" in p.families}
    evidence = {p.kind for p in PROCEDURES if p.step_evidence}
    assert analysed == procedures.STEP_KINDS == {"frequency_step", "frequency_ramp",
                                                 "gate_ramp", "load_step", "file"}
    assert evidence == {"frequency_step", "frequency_ramp", "gate_ramp", "load_step"}
    assert analysed - evidence == {"file"}


def test_every_family_a_metric_needs_is_some_procedures():
    named = {f for p in PROCEDURES for f in p.families} | {"any", "closed_loop"}
    assert {family for family, _, _ in METRIC_SCOPE.values()} <= named
    assert families("gate_ramp", "open_loop") == {"any", "step"}  # no droop, the loop open
    assert families("load_step", "closed_loop") == {"any", "step", "droop", "closed_loop"}


def test_the_reports_words_and_figures_are_the_procedures(example_plan):
    """What the report computes today is what the procedures declare (for it to read)."""
    from campaign.report.chapters.test_figures import driver, test_figure_kinds
    from campaign.report.chapters.words import KIND_TEXT, SIGNAL_TEXT, disturbance_text
    from campaign.signals import TABLE

    assert KIND_TEXT == {p.kind: p.words for p in PROCEDURES}
    assert SIGNAL_TEXT == {s.name: s.words for s in TABLE}
    tests = _examples(example_plan)
    tests.append(example_plan.test(4).model_copy(update={"pss": True}))
    for test in tests:
        assert procedures.figure_kinds(test) == test_figure_kinds(test), test.number
        assert procedures.drive(test.disturbance).name == driver(test)
        assert procedures.describe(test.disturbance, example_plan.unit) == \
            disturbance_text(test, example_plan)


@pytest.mark.parametrize("first", ["campaign.procedures", "campaign.procedures.file",
                                   "campaign.analysis.scope", "campaign.analysis.results",
                                   "campaign.plan.schema.disturbances",
                                   "campaign.simulator.disturbances"])
def test_the_procedures_and_the_plan_load_whichever_comes_first(first):
    code = f"import {first}, campaign.plan; print(len(campaign.plan.schema.OPEN_LOOP_KINDS))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip() == "5", out.stderr
