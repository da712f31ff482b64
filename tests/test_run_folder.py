"""Run folders read back without trusting them: edited files, paths that leave the folder,
checksums, stale partial folders, validation history and stale reports."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from plan.cases import short_plan

from campaign import run_folder as rf
from campaign.errors import PlanError, RunError
from campaign.runner import run_plan
from campaign.validation.validate import _write_validation, read_run


@pytest.fixture(scope="module")
def source_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("rf")
    return run_plan(short_plan(folder), out=folder / "run").folder


@pytest.fixture
def run(source_run, tmp_path):
    dest = tmp_path / "run"
    shutil.copytree(source_run, dest)
    return dest


def _edit_json(path, change):
    data = json.loads(path.read_text())
    new = change(data)
    data = new if isinstance(new, list) else data  # a change may replace the whole object
    path.write_text(json.dumps(data))


def test_a_fresh_run_reads_back_without_warnings(run):
    r = rf.open_run(run)
    assert r.warnings == []
    assert r.test_numbers == [1, 4]
    assert r.trace(1).time_s[0] == 0.0
    manifest = json.loads((run / "manifest.json").read_text())
    assert manifest["results_sha256"] == rf.sha256_file(run / "results.json")
    assert all(len(e["sha256"]) == 64 for e in manifest["tests"])


@pytest.mark.parametrize("change, match", [
    (lambda m: [m], r"manifest.json: expected a JSON object, found a list"),
    (lambda m: m["tests"][0].pop("trace"), r"manifest.json: tests\[0\].trace: missing"),
    (lambda m: m["tests"][0].update(number="x"), r"tests\[0\].number: 'x' is not a test number"),
    (lambda m: m["tests"][0].update(number=True), r"tests\[0\].number: True is not a test"),
    (lambda m: m["tests"][1].update(number=1), r"tests\[1\].number: test #1 appears twice"),
    (lambda m: m.update(tests={}), r"manifest.json: tests: missing or not a list"),
    (lambda m: m.update(source="lab"), r"manifest.json: source: 'lab', not 'sim' or 'bench'"),
    (lambda m: m.pop("plan"), r"manifest.json: plan: missing"),
    (lambda m: m["tests"][0].update(notes="x"), r"tests\[0\].notes: not a list of strings"),
    (lambda m: m["tests"][0].update(trace="../../outside/fake-trace.csv"),
     r"tests\[#1\].trace: '../../outside/fake-trace.csv' leaves the run folder"),
    (lambda m: m["tests"][0].update(trace="/etc/passwd"),
     r"tests\[#1\].trace: '/etc/passwd' is an absolute path"),
    (lambda m: m["tests"][0].update(number=99), r"tests: test #99 is not in the run's plan"),
])
def test_an_edited_manifest_is_one_line(run, change, match):
    _edit_json(run / "manifest.json", change)
    with pytest.raises(RunError, match=match) as err:
        rf.open_run(run)
    assert "\n" not in str(err.value)
    with pytest.raises(RunError, match=match):
        read_run(run)  # what validate reads


@pytest.mark.parametrize("change, match", [
    (lambda r: r["tests"].update({"1": None}), r"results.json: tests.1: null, not an object"),
    (lambda r: r.update(tests=[]), r"results.json: tests: missing, empty or not an object"),
    (lambda r: r["tests"].update({"x": {}}), r"tests.x: test 'x' is not in the run's plan"),
    (lambda r: r["tests"]["1"].update(figures=[]), r"tests.1.figures: not an object"),
    (lambda r: r["tests"]["1"]["expectations"].append(3),
     r"tests.1.expectations\[\d+\]: not an expectation"),
])
def test_edited_results_are_one_line(run, change, match):
    _edit_json(run / "results.json", change)
    with pytest.raises(RunError, match=match):
        rf.open_run(run)


def test_a_trace_symlinked_out_of_the_folder_is_refused(run, tmp_path):
    outside = tmp_path / "outside.csv"
    shutil.copy(run / "tests/1/trace.csv", outside)
    (run / "tests/1/trace.csv").unlink()
    (run / "tests/1/trace.csv").symlink_to(outside)
    with pytest.raises(RunError, match=r"tests\[#1\].trace: 'tests/1/trace.csv' leaves the run"):
        rf.open_run(run)


def test_files_edited_after_the_run_are_warned_about(run):
    (run / "plan.yaml").write_text((run / "plan.yaml").read_text() + "\n# edited\n")
    trace = run / "tests/1/trace.csv"
    trace.write_text(trace.read_text().replace("0,", "0.0,", 1))
    r = rf.open_run(run)
    r.trace(1)
    assert any("plan.yaml: edited after the run (the plan as run" in w for w in r.warnings)
    assert any("trace.csv: edited after the run (the trace of test #1" in w for w in r.warnings)


def test_a_trace_that_is_not_numbers_is_one_line(run):
    (run / "tests/1/trace.csv").write_text("time_s,gate_pu\n0,abc\n1,def\n")
    with pytest.raises(RunError, match=r"trace.csv: column 'gate_pu' holds text"):
        rf.open_run(run).trace(1)
    (run / "tests/1/trace.csv").write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(RunError, match=r"trace.csv: "):
        rf.open_run(run).trace(1)


def test_a_broken_plan_copy_is_a_plan_error(run):
    (run / "plan.yaml").write_text("campaign: [")
    with pytest.raises(PlanError, match=r"plan.yaml:"):
        rf.open_run(run)


def test_a_structural_error_in_use_names_the_folder(run):
    r = rf.open_run(run)
    with pytest.raises(RunError, match=r"the report: the run's files do not hold what campaign "
                                       r"wrote \(KeyError"):
        with rf.guard_read(r, "the report"):
            r.result(1)["no such key"]


def test_a_run_folder_runs_again_from_itself(run, tmp_path):
    again = run_plan(run, out=tmp_path / "again", tests=[1])
    a = json.loads((again.folder / "results.json").read_text())["tests"]["1"]
    b = json.loads((run / "results.json").read_text())["tests"]["1"]
    assert a == b
    (run / "plan.yaml").write_text((run / "plan.yaml").read_text() + "\n# edited\n")
    with pytest.raises(RunError, match=r"plan.yaml: edited after the run.*runs again only as"):
        run_plan(run, out=tmp_path / "again2")


def test_a_bench_run_folder_runs_again_its_own_tests(tmp_path):
    first = run_plan(short_plan(tmp_path), out=tmp_path / "b1", source="bench", tests=[1])
    again = run_plan(first.folder, out=tmp_path / "b2", source="bench")  # not test #4
    assert list(again.results) == [1]
    a, b = (json.loads((f / "results.json").read_text())["tests"]
            for f in (first.folder, again.folder))
    assert a == b


def test_inputs_mirror_the_plan_folder(tmp_path):
    plan_dir = tmp_path / "campaigns" / "unit3"
    (plan_dir / "bench").mkdir(parents=True)
    (tmp_path / "data").mkdir()
    (plan_dir / "bench" / "a.csv").write_text("a")
    (tmp_path / "data" / "b.csv").write_text("b")
    out = tmp_path / "run"
    out.mkdir()
    mirror, entries = rf.copy_inputs(out, plan_dir, [
        ("bench/a.csv", plan_dir / "bench" / "a.csv"),
        ("../../data/b.csv", tmp_path / "data" / "b.csv"),
        (str(tmp_path / "data" / "b.csv"), tmp_path / "data" / "b.csv"),
    ])
    assert mirror == "inputs/campaigns/unit3"
    assert [e["copy"] for e in entries] == ["inputs/campaigns/unit3/bench/a.csv",
                                            "inputs/data/b.csv", None]
    # each name as the plan gives it resolves from the mirror to its copy
    assert (out / mirror / "bench/a.csv").read_text() == "a"
    assert (out / mirror / "../../data/b.csv").read_text() == "b"


def test_stale_partial_folders_of_dead_processes_are_removed(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    pid = int(dead.stdout)
    stale = tmp_path / f".run.partial-{pid}"
    (stale / "tests").mkdir(parents=True)
    alive = tmp_path / f".other.partial-{os.getpid()}"
    alive.mkdir()
    mine = tmp_path / ".notes.partial-abc"  # not a partial name: never touched
    mine.mkdir()
    removed = rf.remove_stale_partials(tmp_path)
    assert removed == [stale]
    assert not stale.exists() and alive.exists() and mine.exists()


def test_a_failed_write_leaves_nothing(tmp_path):
    def write(tmp):
        (tmp / "x").write_text("x")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        rf.create_folder(tmp_path / "run", write)
    assert list(tmp_path.iterdir()) == []


def _fake_validation(run_dir, tests):
    trace = read_run(run_dir)[2]
    sims = {n: trace[n] for n in tests}
    result = {"run": str(run_dir), "created": rf.now_iso(), "tests": tests,
              "verdict": "adequate", "causes": [], "change_nrmse": {}, "warnings": []}
    _write_validation(run_dir, result, tests, trace, sims, sims, sims)
    return result


def test_validation_keeps_the_earlier_one_and_marks_reports_stale(run):
    # a report recorded as made from the folder as it is now
    (run / "report.pdf").write_bytes(b"%PDF-1.7 made by campaign")
    rf.record_report(run, run / "report.pdf", None)
    first = _fake_validation(run, [1, 4])
    assert first["replaced"] is None
    assert len(first["stale_reports"]) == 1
    assert first["stale_reports"][0].startswith("report.pdf (made ")
    assert first["stale_reports"][0].endswith("does not show this validation; render it again")
    second = _fake_validation(run, [1])
    assert second["replaced"].endswith("(tests #1, #4, verdict adequate, "
                                       f"{first['created']}) kept as validation-1.json")
    kept = json.loads((run / "validation-1.json").read_text())
    assert kept["tests"] == [1, 4]
    assert sorted(p.name for p in (run / "validation-1").iterdir()) == ["1.csv", "4.csv"]
    assert sorted(p.name for p in (run / "validation").iterdir()) == ["1.csv"]
    assert json.loads((run / "validation.json").read_text())["replaced"] == second["replaced"]
    manifest = json.loads((run / "manifest.json").read_text())
    assert manifest["validation"]["sha256"] == rf.sha256_file(run / "validation.json")
    assert manifest["reports"][0]["stale"] is True
    r = rf.open_run(run)
    assert r.warnings == []
    assert rf.stale_reports(r)[0].startswith("report.pdf (made ")
    third = _fake_validation(run, [4])
    assert "kept as validation-2.json" in third["replaced"]
    assert not [p for p in run.iterdir() if ".partial-" in p.name]


def test_the_overlays_hold_the_mechanical_power_of_a_closed_loop_test(run):
    # the report's "Mechanical power and load" figure draws the models' Sim_pmec from them
    _fake_validation(run, [1, 4])
    columns = pd.read_csv(run / "validation" / "4.csv").columns
    for label in ("measured", "plan", "extended", "classical"):
        assert f"Sim_pmec_{label}_pu" in columns and f"Sim_pelec_{label}_pu" in columns


def test_own_files_are_only_those_recorded_unchanged(run):
    pdf = run / "report.pdf"
    pdf.write_bytes(b"%PDF-1.7 made by campaign")
    r = rf.open_run(run)
    assert not rf.own_file(r, pdf)  # not recorded
    rf.record_report(run, pdf, None)
    r = rf.open_run(run)
    assert rf.own_file(r, pdf)
    pdf.write_bytes(b"%PDF-1.7 annotated by the engineer")
    assert not rf.own_file(r, pdf)
    assert not rf.own_file(r, run / "plan.yaml")


def test_own_assets_need_the_mark_and_only_figures(tmp_path):
    folder = tmp_path / "report_files"
    folder.mkdir()
    (folder / "fig-01.svg").write_text("<svg/>")
    assert not rf.own_assets(folder)
    (folder / rf.ASSETS_MARK).write_text("")
    assert rf.own_assets(folder)
    (folder / "notes.docx").write_text("the engineer's")
    assert not rf.own_assets(folder)


def test_read_json_refuses_what_is_not_a_json_object(tmp_path):
    p = tmp_path / "x.json"
    for content, match in ((b"\xff\xfe", "not UTF-8"), (b"[1]", "found a list"),
                           (b"{", r"x.json:1: not valid JSON"),
                           (b"[" * 100_000 + b"]" * 100_000, "nested too deeply|not valid")):
        p.write_bytes(content)
        with pytest.raises(RunError, match=match):
            rf.read_json(p)
    assert np.isclose(rf.MAX_JSON_BYTES, 2e8)
