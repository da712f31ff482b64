"""Simulate, record as the bench would in each format, import, analyse: same results.

Also the example plan's own bench recordings give the methodology's results.
"""

import json
import shutil
from pathlib import Path

import pytest
import yaml

from campaign.bench.synthetic import write_recording
from campaign.plan import load_plan
from campaign.runner import run_plan

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "plans" / "example.yaml"


def _plan_in(tmp_path, fmt):
    """The example with Tests #1 (shortened) and #4 recorded in ``fmt``."""
    data = yaml.safe_load(EXAMPLE.read_text())
    tests = {t["number"]: t for t in data["tests"]}
    keep = [tests[1], tests[4]]
    keep[0]["duration_s"] = 200
    ext = {"csv": "csv", "comtrade": "cfg", "mat": "mat"}[fmt]
    for t in keep:
        rec = t["recording"]
        rec["file"] = f"bench/test{t['number']}.{ext}"
        rec["time_channel"] = "Time" if fmt != "comtrade" else None
        if rec["time_channel"] is None:
            del rec["time_channel"]
    data["tests"] = keep
    path = tmp_path / "plan.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.mark.parametrize("fmt", ["csv", "comtrade", "mat"])
def test_a_recording_in_each_format_gives_the_simulated_results(tmp_path, fmt):
    path = _plan_in(tmp_path, fmt)
    plan = load_plan(path)
    for t in plan.tests:
        write_recording(plan, t, tmp_path, seed=t.number)
    sim = run_plan(path, out=tmp_path / "run-sim", source="sim")
    bench = run_plan(path, out=tmp_path / "run-bench", source="bench")
    res_sim = json.loads((sim.folder / "results.json").read_text())["tests"]
    res_bench = json.loads((bench.folder / "results.json").read_text())["tests"]
    compared = 0
    for n in ("1", "4"):
        for es, eb in zip(res_sim[n]["expectations"], res_bench[n]["expectations"], strict=True):
            if es.get("actual") is None:
                continue
            # within the recording's noise (1e-3 pu on power, 2e-4 pu on the stroke)
            assert eb["actual"] == pytest.approx(es["actual"], abs=max(4e-3, 0.05 * abs(es["actual"]))), \
                (fmt, n, es["metric"])
            assert eb["verdict"] == es["verdict"]
            compared += 1
        fs, fb = res_sim[n]["figures"], res_bench[n]["figures"]
        assert fb["droop"]["measured_droop_pu"] == pytest.approx(fs["droop"]["measured_droop_pu"], rel=0.05)
    assert compared >= 5
    manifest = json.loads((bench.folder / "manifest.json").read_text())
    files = [i for i in manifest["inputs"][1:]]
    # one recording per test (a COMTRADE record with its .dat), each copied with its checksum
    assert len(files) == (4 if fmt == "comtrade" else 2)
    assert all(len(i["sha256"]) == 64 for i in manifest["inputs"])
    for i in files:
        assert (bench.folder / i["copy"]).read_bytes() == (tmp_path / i["declared"]).read_bytes()

    # the run folder runs again from its own copies, with the original inputs gone
    shutil.rmtree(tmp_path / "bench")
    again = run_plan(bench.folder, out=tmp_path / "run-again", source="bench")  # its tests
    res_again = json.loads((again.folder / "results.json").read_text())["tests"]
    assert res_again == res_bench


def test_the_example_bench_recordings_give_the_methodology_results(tmp_path):
    plan_dir = tmp_path / "plans"
    shutil.copytree(ROOT / "plans", plan_dir, ignore=shutil.ignore_patterns("__pycache__"))
    run = run_plan(plan_dir / "example.yaml", out=tmp_path / "bench", source="bench", tests=[1, 4])
    res = json.loads((run.folder / "results.json").read_text())["tests"]
    t1 = res["1"]
    change = t1["figures"]["step"]["TU_pelec"]["change"]
    assert change == pytest.approx(0.10, abs=0.005)  # Test #1: +10 % power in steady state
    hammer = t1["figures"]["water_hammer"]["TU_pelec"]
    assert hammer["depth_pu"] < -0.01  # the power first falls against the opening gate
    assert 0 < hammer["duration_s"] < 3
    t4 = res["4"]
    assert t4["figures"]["stable"] is True  # Test #4: stable closed loop
    droop = t4["figures"]["droop"]
    assert droop["measured_droop_pu"] == pytest.approx(0.05, rel=0.05)  # droop-consistent
    assert all(e["verdict"] == "pass" for e in t1["expectations"] + t4["expectations"])
