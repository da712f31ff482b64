"""``run_plan``: the run folder's manifest, plan copy and traces; never overwritten, never
half-written."""

from __future__ import annotations

import datetime as _dt
import hashlib
import importlib.metadata
import json
import re

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

# tests/plan/cases.py: tests/ is on sys.path (pytest's rootdir-relative imports)
from plan.cases import SHORT_DURATION_S, leftovers, short_plan, unreachable_test_2

import campaign.runner
from campaign.errors import PlanError, RunError, SimulationError
from campaign.plan import SIGNALS, load_plan
from campaign.runner import run_plan
from campaign.simulator import initial_conditions


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("run")
    plan_path = short_plan(folder)
    calls = []
    summary = run_plan(plan_path, out=folder / "out", progress=lambda *a: calls.append(a))
    manifest = json.loads((folder / "out" / "manifest.json").read_text(encoding="utf-8"))
    return plan_path, summary, manifest, calls


def test_folder_layout(run):
    plan_path, summary, _, _ = run
    folder = plan_path.parent / "out"
    assert summary.folder == folder
    for name in ("manifest.json", "plan.yaml", "tests/1/trace.csv", "tests/4/trace.csv"):
        assert (folder / name).is_file(), name
    assert sorted(p.name for p in (folder / "tests").iterdir()) == ["1", "4"]
    assert leftovers(plan_path.parent) == ["out"]  # no .partial folder


def test_plan_copy_is_byte_identical(run):
    plan_path, summary, _, _ = run
    assert (summary.folder / "plan.yaml").read_bytes() == plan_path.read_bytes()


def test_manifest_plan_checksum(run):
    plan_path, _, manifest, _ = run
    sha = hashlib.sha256(plan_path.read_bytes()).hexdigest()
    assert manifest["plan"]["sha256"] == sha
    assert manifest["plan"]["copy"] == "plan.yaml"
    assert {"file": str(plan_path), "sha256": sha} in manifest["inputs"]


def test_manifest_versions_and_time(run):
    _, _, manifest, _ = run
    versions = manifest["versions"]
    for name in ("numpy", "numba", "scipy", "pandas", "pydantic"):
        assert versions[name] == importlib.metadata.version(name)
    created = _dt.datetime.fromisoformat(manifest["created"])
    assert created.tzinfo is not None
    assert abs(_dt.datetime.now(_dt.timezone.utc) - created) < _dt.timedelta(minutes=10)
    assert manifest["source"] == "sim"


def test_manifest_per_unit_bases(run):
    _, _, manifest, _ = run
    bases = manifest["per_unit_bases"]
    assert bases["power"]["base"] == 95 and bases["power"]["unit"] == "MW"
    assert "TU_pelec" in bases["power"]["applies_to"]
    assert bases["frequency"]["base"] == 60
    assert bases["head"]["base"] == 60
    assert bases["flow"]["base"] == 170
    assert (bases["stroke"]["closed_mm"], bases["stroke"]["open_mm"]) == (12, 512)


def test_manifest_initial_conditions_are_the_computed_ones(run):
    plan_path, _, manifest, _ = run
    plan = load_plan(plan_path)
    entries = {e["number"]: e for e in manifest["tests"]}
    assert sorted(entries) == [1, 4]
    for number, planned_pct in ((1, 73.0), (4, 79.0)):
        ic, _ = initial_conditions(plan, plan.test(number))
        got = entries[number]["initial_conditions"]["model"]
        assert_allclose(got["stroke_pu"], ic.stroke_pu, rtol=1e-8)  # 9 significant digits
        assert 0.0 < got["stroke_pu"] < 1.0
        assert got["stroke_pct_planned"] == planned_pct
        assert_allclose(got["power_mw"], plan.test(number).operating_point.power_mw, rtol=1e-9)
        assert entries[number]["trace"] == f"tests/{number}/trace.csv"


def test_trace_columns_and_time_step(run):
    _, summary, _, _ = run
    for number in (1, 4):
        trace = pd.read_csv(summary.folder / "tests" / str(number) / "trace.csv")
        assert list(trace.columns) == ["time_s"] + [f"{name}_pu" for name in SIGNALS]
        time_s = trace["time_s"].to_numpy()
        assert time_s[0] == 0.0
        assert_allclose(np.diff(time_s), 0.01, atol=1e-9)
        assert_allclose(time_s[-1], SHORT_DURATION_S)
        assert np.all(np.isfinite(trace.to_numpy()))


def test_trace_holds_the_simulated_signals(run):
    _, summary, _, _ = run
    trace = pd.read_csv(summary.folder / "tests" / "1" / "trace.csv")
    result = summary.results[1]
    for name in ("gate", "TU_pelec", "freq_dev"):
        assert_allclose(trace[f"{name}_pu"], result.signals[name], rtol=1e-6, atol=1e-9)


def test_progress_reports_each_stage(run):
    # campaign.progress: each stage starts at 0 with its total, counted stages end at total
    *_, calls = run
    assert [c[:3] for c in calls] == [
        ("Reading the plan", 0, None),
        ("Simulating", 0, 2), ("Simulating", 1, 2), ("Simulating", 2, 2),
        ("Analysis", 0, 2), ("Analysis", 0, 2), ("Analysis", 1, 2), ("Analysis", 2, 2),
        ("Writing the run folder", 0, None),
    ]
    assert calls[1][3].startswith("#1 ") and calls[2][3].startswith("#4 ")


def test_existing_folder_is_never_overwritten(run):
    plan_path, summary, _, _ = run
    before = (summary.folder / "manifest.json").read_bytes()
    with pytest.raises(RunError, match=r"the run folder exists already; runs are never overwritten"):
        run_plan(plan_path, out=summary.folder)
    assert (summary.folder / "manifest.json").read_bytes() == before


def test_unknown_test_number(tmp_path):
    plan_path = short_plan(tmp_path)
    with pytest.raises(RunError, match=r"no test #99 in the plan \(tests: #1, #4\)"):
        run_plan(plan_path, out=tmp_path / "out", tests=[99])
    assert leftovers(tmp_path) == []


def test_unknown_source(tmp_path):
    with pytest.raises(RunError, match=r"^--source lab: unknown source; expected 'sim'"):
        run_plan(short_plan(tmp_path), out=tmp_path / "out", source="lab")


def test_bad_plan_writes_nothing(tmp_path):
    plan_path = short_plan(tmp_path, change=lambda d: d["servo"].update(valve_time_constant_s=-1))
    with pytest.raises(PlanError, match=r"servo\.valve_time_constant_s: got -1; expected"):
        run_plan(plan_path, out=tmp_path / "out")
    assert leftovers(tmp_path) == []


def test_unreachable_operating_point_writes_nothing(tmp_path):
    plan_path = short_plan(tmp_path, numbers=(1, 2), change=unreachable_test_2)
    with pytest.raises(SimulationError, match=rf"^{re.escape(str(plan_path))}: "
                       r"tests\[#2\]\.operating_point\.power_mw: 200 MW "
                       r".*cannot be reached.* give 0-0\.\d+ pu \(1 pu = 95 MW\)"):
        run_plan(plan_path, out=tmp_path / "out")
    assert leftovers(tmp_path) == []


def test_failure_while_writing_leaves_no_folder(tmp_path, monkeypatch):
    written = []
    real = campaign.runner.write_trace

    def write_then_fail(trace, path):
        if written:
            raise OSError(28, "No space left on device")
        real(trace, path)
        written.append(path)

    monkeypatch.setattr(campaign.runner, "write_trace", write_then_fail)
    plan_path = short_plan(tmp_path)
    out = tmp_path / "out"
    with pytest.raises(RunError, match=rf"^{re.escape(str(out))}: cannot write the run folder "
                       r"\(No space left on device\); nothing was kept$"):
        run_plan(plan_path, out=out)
    assert len(written) == 1  # it failed midway, after the first trace
    assert leftovers(tmp_path) == []


def test_only_the_chosen_tests(tmp_path):
    summary = run_plan(short_plan(tmp_path), out=tmp_path / "out", tests=[4])
    assert list(summary.results) == [4]
    assert sorted(p.name for p in (tmp_path / "out" / "tests").iterdir()) == ["4"]


def test_manifest_numbers_are_rounded(run):
    # the model's initial power was written 74.99999999999994 MW
    _, _, manifest, _ = run
    text = json.dumps(manifest)
    assert not re.search(r"\d\.\d{12,}", text), re.search(r"\d\.\d{12,}", text)
    powers = [t["initial_conditions"]["model"]["power_mw"] for t in manifest["tests"]
              if (t.get("initial_conditions") or {}).get("model")]
    assert powers and all(p == round(p, 6) for p in powers)
