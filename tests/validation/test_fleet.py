"""A fleet of bench runs validated side by side (:mod:`campaign.validation.fleet`): the local
pool and a Dask cluster give what :func:`validate_run` gives on each run folder alone; the
engine's known answers; ``campaign validate RUN_DIR RUN_DIR ...`` through typer's
``CliRunner``: ``--json``, a bad run folder among good ones, the refusals, an unreachable
scheduler and a missing ``distributed``, each one line and exit code 2.

The two run folders are small: one test each, 40 s at the copy's 5 ms step, with a hidden
effect the diagnosis names in about a second. Every validation writes into a copy of them.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import sys
import time
from pathlib import Path

import pytest
import yaml
from numpy.testing import assert_allclose
from typer.testing import CliRunner

from campaign.bench.synthetic import write_recording
from campaign.cli import app
from campaign.plan import load_plan
from campaign.runner import run_plan
from campaign.validation import fleet
from campaign.validation.fleet import FleetError, FleetResult, map_jobs, validate_runs
from campaign.validation.validate import validate_run

from .campaigns import bench_plan_file, with_effects

RUNS = {
    # label: (the test recorded, the hidden effect: hypothesis -> parameter values)
    "dead_time": (1, {"servo_dead_time": {"dead_time_s": 0.25}}),
    "transducer": (4, {"power_transducer_lag": {"lag_s": 0.5}}),
}
"""The fleet's run folders: one test each, with the effect the unit has and the plan lacks."""

DURATION_S = 40.0
"""Each test's length in the run folders [s] (the disturbance at 10 s)."""

ANSI = re.compile(r"\x1b\[[0-9;]*m")


def _build(folder: Path, number: int, effects: dict) -> Path:
    """A bench run folder of Test #``number`` recorded on a unit with ``effects``."""
    plan_path = bench_plan_file(folder)
    data = yaml.safe_load(plan_path.read_text())
    for t in data["tests"]:
        if t["number"] == number:
            t["duration_s"] = DURATION_S
    plan_path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    plan = load_plan(plan_path)
    write_recording(plan, plan.test(number), folder, truth=with_effects(plan, effects),
                    seed=1000 + number)
    run_plan(plan_path, folder / "run", source="bench", tests=[number])
    return folder / "run"


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, Path]:
    """Label -> a bench run folder never validated (copy it before validating)."""
    root = tmp_path_factory.mktemp("fleet")
    return {label: _build(root / label, n, effects) for label, (n, effects) in RUNS.items()}


@pytest.fixture(scope="module")
def alone(runs, tmp_path_factory) -> dict[str, dict]:
    """Label -> validate_run's result on a copy of that run folder alone, in this process."""
    root = tmp_path_factory.mktemp("alone")
    return {label: validate_run(shutil.copytree(run, root / label), workers=1)
            for label, run in runs.items()}


def copies(runs: dict, folder: Path, *labels: str) -> list[Path]:
    """Fresh copies of the run folders ``labels`` in ``folder``."""
    return [Path(shutil.copytree(runs[label], folder / label)) for label in labels]


def causes(result: dict) -> dict:
    return {c["name"]: c["parameters"] for c in result["causes"]}


def assert_same_validation(got: dict, expected: dict) -> None:
    """The same verdict and causes, the causes' values to 1e-9."""
    assert got["verdict"] == expected["verdict"]
    g, e = causes(got), causes(expected)
    assert list(g) == list(e)
    for name in e:
        assert list(g[name]) == list(e[name]), name
        assert_allclose(list(g[name].values()), list(e[name].values()), rtol=1e-9,
                        atol=1e-12, err_msg=name)


def test_each_run_alone_names_its_hidden_effect(alone):
    # the known answers the fleet's runs are compared on: a fleet that mixed them up fails
    assert causes(alone["dead_time"]).keys() == {"servo_dead_time"}
    assert causes(alone["dead_time"])["servo_dead_time"]["dead_time_s"] == pytest.approx(
        0.25, abs=0.02)
    assert causes(alone["transducer"]).keys() == {"power_transducer_lag"}
    assert causes(alone["transducer"])["power_transducer_lag"]["lag_s"] == pytest.approx(
        0.5, abs=0.05)


# ----------------------------------------------------------------- the engine


def square_and_pid(x: int) -> tuple[int, int]:
    """A job: the square of ``x`` and the process that computed it."""
    return x * x, os.getpid()


def fail_on_three(x: int) -> int:
    if x == 3:
        raise ValueError(f"job {x} fails")
    return x


@pytest.mark.parametrize("workers", [1, 2])
def test_map_jobs_gives_every_index_once_with_its_result(workers):
    calls = []
    got = list(map_jobs(square_and_pid, range(5), workers=workers, stage="Squares",
                        progress=lambda *call: calls.append(call)))
    assert sorted(i for i, _ in got) == [0, 1, 2, 3, 4]
    assert all(result[0] == i * i for i, result in got)
    pids = {result[1] for _, result in got}
    if workers == 1:  # in this process, in order
        assert [i for i, _ in got] == [0, 1, 2, 3, 4]
        assert pids == {os.getpid()}
    else:
        assert os.getpid() not in pids
    assert calls[0] == ("Squares", 0, 5, "")
    assert [c[1] for c in calls] == [0, 1, 2, 3, 4, 5]
    assert {c[2] for c in calls} == {5}
    assert sorted(c[3] for c in calls[1:]) == ["0", "1", "2", "3", "4"]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_job_that_raises_raises_in_the_caller(workers):
    with pytest.raises(ValueError, match="job 3 fails"):
        list(map_jobs(fail_on_three, range(5), workers=workers))


def test_map_jobs_refuses_no_workers():
    with pytest.raises(FleetError, match="workers=0"):
        list(map_jobs(abs, [1], workers=0))


# ----------------------------------------------------------------- the local pool


def test_local_pool_validates_as_each_run_alone(runs, alone, tmp_path):
    folders = copies(runs, tmp_path, "transducer", "dead_time")
    calls = []
    results = validate_runs(folders, workers=2, progress=lambda *call: calls.append(call))
    assert [r.run_dir for r in results] == folders  # the order given, whatever finished first
    assert all(isinstance(r, FleetResult) and r.error is None for r in results)
    for label, r in zip(["transducer", "dead_time"], results, strict=True):
        assert_same_validation(r.result, alone[label])
        assert json.loads((r.run_dir / "validation.json").read_text())["run"] == str(r.run_dir)
    assert [c[:3] for c in calls] == [("Validating runs", k, 2) for k in range(3)]
    assert {c[3] for c in calls[1:]} == {str(f) for f in folders}


def test_a_run_folder_named_twice_is_refused(runs, tmp_path):
    [folder] = copies(runs, tmp_path, "dead_time")
    with pytest.raises(FleetError, match=r"named twice \(the folder of .*dead_time\)"):
        validate_runs([folder, tmp_path / "." / "dead_time" / ".." / "dead_time"])
    assert not (folder / "validation.json").exists()


# ----------------------------------------------------------------- a Dask cluster


@pytest.fixture(scope="module")
def cluster():
    """A local Dask cluster of two worker processes, closed after the module's tests."""
    try:
        import distributed
    except ImportError:
        pytest.skip("distributed is not installed (pip install -e '.[test]' installs it)")
    local = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                     dashboard_address=None)
    try:
        yield local
    finally:
        local.close()


def test_dask_cluster_validates_as_each_run_alone(runs, alone, cluster, tmp_path):
    folders = copies(runs, tmp_path, "dead_time", "transducer")
    missing = tmp_path / "missing"
    results = validate_runs([*folders, missing], scheduler=cluster.scheduler_address)
    assert [r.run_dir for r in results] == [*folders, missing]
    for label, r in zip(["dead_time", "transducer"], results[:2], strict=True):
        assert r.error is None
        assert_same_validation(r.result, alone[label])
        assert (r.run_dir / "validation.json").exists()
    assert results[2].result is None
    assert results[2].error == f"{missing.absolute()}: no such run folder"


def test_dask_cluster_map_jobs_known_answers(cluster):
    got = dict(map_jobs(square_and_pid, range(5), scheduler=cluster.scheduler_address))
    assert {i: r[0] for i, r in got.items()} == {i: i * i for i in range(5)}
    assert os.getpid() not in {r[1] for r in got.values()}
    with pytest.raises(ValueError, match="job 3 fails"):
        list(map_jobs(fail_on_three, range(5), scheduler=cluster.scheduler_address))


def test_without_distributed_a_scheduler_is_one_line_saying_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # `import distributed` fails
    with pytest.raises(FleetError, match=r"not installed.*pip install 'campaign\[fleet\]'"):
        list(map_jobs(abs, [1], scheduler="tcp://127.0.0.1:8786"))


# ----------------------------------------------------------------- the command line


def invoke(*args):
    result = CliRunner().invoke(app, [str(a) for a in args], prog_name="campaign")
    result.out = ANSI.sub("", result.stdout)
    result.err = ANSI.sub("", result.stderr)
    return result


def one_error_line(result, *parts: str) -> str:
    """Exit code 2, one line ``error: ...`` on stderr naming ``parts``, no traceback."""
    assert result.exit_code == 2, (result.exit_code, result.exception, result.output)
    assert "Traceback" not in result.output
    lines = result.err.splitlines()
    assert len(lines) == 1, result.err
    assert lines[0].startswith("error: ")
    for part in parts:
        assert part in lines[0], (part, lines[0])
    return lines[0]


def test_cli_json_lists_each_run_with_its_validation(runs, alone, tmp_path):
    folders = copies(runs, tmp_path, "dead_time", "transducer")
    result = invoke("validate", *folders, "--json", "--workers", "2")
    assert result.exit_code == 0, result.output
    assert result.stderr == ""
    listed = json.loads(result.stdout)
    assert [(x["run"], x["error"]) for x in listed] == [(str(f), None) for f in folders]
    for label, x, folder in zip(["dead_time", "transducer"], listed, folders, strict=True):
        assert x["validation"]["verdict"] == "extended"
        assert_same_validation(x["validation"], alone[label])
        assert x["validation"] == json.loads((folder / "validation.json").read_text())


def test_cli_table_then_one_error_line_per_bad_run_folder(runs, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # short names: the table's rows on one line each
    [good] = copies(runs, tmp_path, "dead_time")
    run_plan(good / "plan.yaml", "sim", source="sim", tests=[1])  # not a bench run
    result = invoke("validate", "missing", "dead_time", "sim", "--workers", "2")
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert (good / "validation.json").exists()  # validated and written all the same
    assert not (tmp_path / "sim" / "validation.json").exists()
    rows = {line.split()[0]: line.split()[1:] for line in result.out.splitlines()
            if line.split() and line.split()[0] in {"missing", "dead_time", "sim"}}
    assert list(rows) == ["missing", "dead_time", "sim"]
    assert rows["dead_time"][:2] == ["extended", "servo_dead_time:"]
    assert rows["dead_time"][2].startswith("dead_time_s=0.2")
    assert rows["missing"] == ["error"] and rows["sim"] == ["error"]
    assert "Written: validation.json in 1 run folder; 2 could not be validated" in result.out
    assert result.err.splitlines() == [
        "error: missing: no such run folder",
        "error: sim: a sim run; validation needs a bench run (campaign run PLAN --source "
        "bench)"]


def test_cli_write_plan_takes_one_run_folder(runs, tmp_path):
    folders = copies(runs, tmp_path, "dead_time", "transducer")
    one_error_line(invoke("validate", *folders, "--write-plan", tmp_path / "x.yaml"),
                   "--write-plan takes one run folder (2 given)")
    assert not any((f / "validation.json").exists() for f in folders)


def test_cli_refuses_a_run_folder_named_twice(runs, tmp_path):
    [folder] = copies(runs, tmp_path, "dead_time")
    one_error_line(invoke("validate", folder, folder / ".." / "dead_time"),
                   str(folder), "named twice")
    assert not (folder / "validation.json").exists()


def test_cli_unreachable_scheduler_is_one_line_naming_it(runs, tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr(fleet, "CONNECT_TIMEOUT_S", 1.0)
    folders = copies(runs, tmp_path, "dead_time", "transducer")
    for args in (folders, folders[:1]):  # a fleet, and one run folder on the cluster
        start = time.monotonic()
        result = invoke("validate", *args, "--scheduler", "tcp://127.0.0.1:9")
        one_error_line(result, "tcp://127.0.0.1:9", "cannot reach the Dask scheduler")
        assert time.monotonic() - start < 8
    assert not any((f / "validation.json").exists() for f in folders)


def test_cli_without_distributed_says_how_to_install(runs, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    folders = copies(runs, tmp_path, "dead_time", "transducer")
    one_error_line(invoke("validate", *folders, "--scheduler", "tcp://127.0.0.1:8786"),
                   "pip install 'campaign[fleet]'")


def test_cli_scheduler_and_workers_together_are_refused(runs, tmp_path):
    [folder] = copies(runs, tmp_path, "dead_time")
    one_error_line(invoke("validate", folder, "--scheduler", "tcp://127.0.0.1:9",
                          "--workers", "2"), "--workers", "--scheduler")


def test_cli_one_run_folder_on_the_cluster_prints_the_single_run_output(runs, alone,
                                                                        cluster, tmp_path):
    [folder] = copies(runs, tmp_path, "dead_time")
    result = invoke("validate", folder, "--json", "--scheduler", cluster.scheduler_address)
    assert result.exit_code == 0, result.output
    got = json.loads(result.stdout)
    assert_same_validation(got, alone["dead_time"])
    assert got == json.loads((folder / "validation.json").read_text())
    result = invoke("validate", shutil.copytree(runs["transducer"], tmp_path / "t"),
                    "--scheduler", cluster.scheduler_address)
    assert result.exit_code == 0, result.output
    assert result.out.startswith("Verdict: extended")
