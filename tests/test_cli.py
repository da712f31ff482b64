"""The ``campaign`` command line through typer's ``CliRunner``: ``--json`` equals the library
call; every bad input is exit code 2 and one line on stderr, never a traceback."""

from __future__ import annotations

import json
import re

import pytest

# tests/plan/cases.py: tests/ is on sys.path (pytest's rootdir-relative imports)
from plan.cases import (
    BAD_PLANS,
    EXAMPLE,
    characteristics,
    leftovers,
    short_plan,
    unreachable_test_2,
)
from typer.testing import CliRunner

import campaign.cli
import campaign.runner
from campaign.cli import app, plan_summary
from campaign.errors import PlanError
from campaign.plan import load_plan

ANSI = re.compile(r"\x1b\[[0-9;]*m")


def invoke(*args: str):
    result = CliRunner().invoke(app, [str(a) for a in args])
    result.out = ANSI.sub("", result.stdout)
    result.err = ANSI.sub("", result.stderr)
    return result


def assert_user_error(result, *parts: str) -> str:
    """Exit code 2, one line on stderr naming ``parts``, no traceback; returns the line."""
    assert result.exit_code == 2, (result.exit_code, result.exception, result.output)
    assert "Traceback" not in result.output
    lines = result.err.splitlines()
    assert len(lines) == 1, result.err
    assert lines[0].startswith("error: ")
    for part in parts:
        assert part in lines[0], (part, lines[0])
    return lines[0]


# ----------------------------------------------------------------- plan


def test_help_without_arguments():
    result = invoke()
    assert "plan" in result.output and "run" in result.output and "demo" in result.output


def test_plan_lists_the_tests():
    result = invoke("plan", EXAMPLE)
    assert result.exit_code == 0, result.output
    assert "Preparation data" in result.out
    assert "Tests and initial conditions" in result.out
    assert "Equation 1" in result.out  # Tw computed from the conduits
    rows = {int(m[1]) for m in re.finditer(r"^\W+(\d+)\W", result.out, re.M)}
    assert rows >= set(range(1, 17))
    for t in plan_summary(EXAMPLE)["tests"]:
        assert f"{t['stroke_pct_computed']:.1f}" in result.out


def test_plan_json_equals_the_library_call():
    result = invoke("plan", EXAMPLE, "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout) == json.loads(json.dumps(plan_summary(EXAMPLE)))
    assert result.stderr == ""


def test_plan_summary_content():
    summary = plan_summary(EXAMPLE)
    plan = load_plan(EXAMPLE)
    assert [t["number"] for t in summary["tests"]] == [t.number for t in plan.tests]
    assert summary["unit"]["rated_turbine_power_mw"] == 95
    assert summary["unit"]["water_starting_time_source"] == "Equation 1"
    assert summary["unit"]["water_starting_time_s"] == pytest.approx(plan.unit.tw_s)
    first = summary["tests"][0]
    assert first["stroke_pct_planned"] == 73
    assert first["power_mw"] == pytest.approx(75)
    assert 60 < first["stroke_pct_computed"] < 80


@pytest.mark.parametrize("command", ["plan", "run"])
@pytest.mark.parametrize("case", BAD_PLANS, ids=lambda c: c.id)
def test_bad_plan_is_one_line_and_exit_2(case, command, tmp_path):
    path, text = case.write(tmp_path)
    args = [command, path] + (["--out", tmp_path / "out"] if command == "run" else [])
    result = invoke(*args)
    with pytest.raises(PlanError, match=case.pattern(path, text)) as library:
        load_plan(path)
    assert assert_user_error(result) == f"error: {library.value}"
    assert leftovers(tmp_path) == []


def test_unreachable_operating_point(tmp_path):
    plan_path = short_plan(tmp_path, numbers=(1, 2), change=unreachable_test_2)
    for args in (["plan", plan_path], ["run", plan_path, "--out", tmp_path / "out"]):
        line = assert_user_error(
            invoke(*args), f"error: {plan_path}: tests[#2].operating_point.power_mw: 200 MW",
            "cannot be reached", "1 pu = 95 MW",
        )
        assert re.search(r"give 0-0\.\d+ pu", line), line  # the reachable range
    assert leftovers(tmp_path) == []


REVERSED_TABLE = """\
  characteristics:
    table:
      stroke_mm: {}
      flow_m3s: [10, 60, 120, 170]
      power_mw: [1, 30, 70, 95]
"""


def reversed_calibration(stroke_mm: str):
    def edit(text):
        text = characteristics(REVERSED_TABLE.format(stroke_mm))(text)
        text = text.replace("stroke_closed_mm: 12.0", "stroke_closed_mm: 512.0")
        return text.replace("stroke_open_mm: 512.0", "stroke_open_mm: 12.0")

    return edit


def test_plan_with_a_reversed_stroke_calibration(tmp_path):
    # a servomotor whose stroke in mm falls as the gate opens: the table runs downwards in mm
    path = tmp_path / "reversed.yaml"
    path.write_text(reversed_calibration("[512, 362, 212, 12]")(EXAMPLE.read_text()))
    result = invoke("plan", path, "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout) == json.loads(json.dumps(plan_summary(path)))
    # the same rows upwards in mm run from open to closed: one line, not a PCHIP traceback
    path.write_text(reversed_calibration("[12, 212, 362, 512]")(EXAMPLE.read_text()))
    assert_user_error(invoke("plan", path), "unit.characteristics.table.stroke_mm: the rows run "
                      "from the open to the closed gate")


# ----------------------------------------------------------------- run


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cli-run")
    plan_path = short_plan(folder, numbers=(1, 2, 4))
    result = invoke("run", plan_path, "--source", "sim", "--tests", "1,4", "--out",
                    folder / "out", "--json")
    return plan_path, folder / "out", result


def test_run_writes_the_layout(run_folder):
    plan_path, out, result = run_folder
    assert result.exit_code == 0, result.output
    for name in ("manifest.json", "plan.yaml", "tests/1/trace.csv", "tests/4/trace.csv"):
        assert (out / name).is_file(), name
    assert sorted(p.name for p in (out / "tests").iterdir()) == ["1", "4"]
    assert (out / "plan.yaml").read_bytes() == plan_path.read_bytes()
    assert leftovers(plan_path.parent) == ["out"]
    manifest = json.loads((out / "manifest.json").read_text())
    assert [e["number"] for e in manifest["tests"]] == [1, 4]


def test_run_json_names_the_folder_and_tests(run_folder):
    _, out, result = run_folder
    summary = json.loads(result.stdout)
    assert summary["folder"] == str(out)
    assert sorted(map(int, summary["tests"])) == [1, 4]


def test_run_twice_never_overwrites(run_folder):
    plan_path, out, _ = run_folder
    before = (out / "manifest.json").read_bytes()
    listing = sorted(str(p.relative_to(out)) for p in out.rglob("*"))
    result = invoke("run", plan_path, "--tests", "1", "--out", out)
    assert_user_error(result, str(out), "exists already")
    assert (out / "manifest.json").read_bytes() == before
    assert sorted(str(p.relative_to(out)) for p in out.rglob("*")) == listing


@pytest.mark.parametrize(
    "tests, message",
    [("99", "no test #99 in the plan (tests: #1, #4)"),
     ("1,x", "--tests '1,x': expected test numbers separated by commas")],
)
def test_run_bad_test_numbers(tests, message, tmp_path):
    result = invoke("run", short_plan(tmp_path), "--tests", tests, "--out", tmp_path / "out")
    assert_user_error(result, message)
    assert leftovers(tmp_path) == []


def test_run_unknown_source(tmp_path):
    result = invoke("run", short_plan(tmp_path), "--source", "lab", "--out", tmp_path / "out")
    assert_user_error(result, "--source lab: unknown source; expected 'sim'")
    assert leftovers(tmp_path) == []


def test_run_folder_that_cannot_be_created(tmp_path):
    (tmp_path / "a-file").write_text("")
    out = tmp_path / "a-file" / "out"
    result = invoke("run", short_plan(tmp_path), "--tests", "4", "--out", out)
    assert_user_error(result, f"{out}: cannot create the run folder")


def _fail_on_second_trace(monkeypatch):
    real, written = campaign.runner.write_trace, []

    def write_then_fail(trace, path):
        if written:
            raise OSError(28, "No space left on device")
        real(trace, path)
        written.append(path)

    monkeypatch.setattr(campaign.runner, "write_trace", write_then_fail)
    return written


def test_failing_run_leaves_no_folder(tmp_path, monkeypatch):
    written = _fail_on_second_trace(monkeypatch)
    out = tmp_path / "out"
    result = invoke("run", short_plan(tmp_path), "--out", out)
    assert_user_error(result, f"{out}: cannot write the run folder (No space left on device)")
    assert len(written) == 1  # it failed midway, after the first trace
    assert leftovers(tmp_path) == []  # neither out nor .out.partial-<pid>


# ----------------------------------------------------------------- demo


def test_demo_plan_is_the_bundled_example():
    bundled = campaign.cli.example_plan()
    assert bundled.read_bytes() == EXAMPLE.read_bytes()


def test_demo_writes_a_run(tmp_path, monkeypatch):
    # the bundled plan's 16 tests take seconds: run the demo on the short copy
    monkeypatch.setattr(campaign.cli, "example_plan", lambda: short_plan(tmp_path))
    out = tmp_path / "demo"
    result = invoke("demo", "--out", out)
    assert result.exit_code == 0, result.output
    assert "Run folder" in result.out
    for source in ("sim", "bench"):  # the simulated run and the run on the recordings
        manifest = json.loads((out / source / "manifest.json").read_text())
        assert manifest["source"] == source
        assert [e["number"] for e in manifest["tests"]] == [1, 4]
        assert sorted(p.name for p in (out / source / "tests").iterdir()) == ["1", "4"]
    assert leftovers(tmp_path) == ["demo"]


def test_demo_refuses_an_existing_folder(tmp_path, monkeypatch):
    monkeypatch.setattr(campaign.cli, "example_plan", lambda: short_plan(tmp_path))
    (tmp_path / "demo").mkdir()
    assert_user_error(invoke("demo", "--out", tmp_path / "demo"), "exists already")
