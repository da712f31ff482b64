"""The ``campaign`` command line through typer's ``CliRunner``: ``--json`` equals the library
call; every bad input is exit code 2 and one line on stderr, never a traceback; an internal
error is one line naming the file of its traceback and exit code 1; user text is never read as
console markup; ``--help`` names its arguments and choices. (Under a real terminal:
``test_terminal.py``; signals: ``test_cli_signals.py``.)"""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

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

import campaign
import campaign.cli
import campaign.plan
import campaign.report
import campaign.report.demo
import campaign.runner
import campaign.validation.validate
from campaign.cli import app, plan_summary
from campaign.errors import PlanError
from campaign.plan import load_plan
from campaign.report import ReportOutput
from campaign.results_io import rounded

ANSI = re.compile(r"\x1b\[[0-9;]*m")


def invoke(*args: str):
    result = CliRunner().invoke(app, [str(a) for a in args], prog_name="campaign")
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
    assert "Tests, their day and initial conditions" in result.out
    assert "Equation 1" in result.out  # Tw computed from the conduits
    # one row per test with its day and amplitude (80 columns: CliRunner's output is no tty)
    header = next(line for line in result.out.splitlines() if line.lstrip().startswith("#"))
    assert header.split()[:3] == ["#", "day", "title"] and "amplitude" in header
    table = result.out.split(header, 1)[1]
    rows = {int(m[1]): int(m[2]) for m in re.finditer(r"^ *(\d+) +(\d+) ", table, re.M)}
    for t in plan_summary(EXAMPLE)["tests"]:
        assert rows[t["number"]] == t["planned_day"]
        row = re.search(rf"^ *{t['number']} .*$", table, re.M)[0]
        assert t["amplitude"] in row and f"{t['stroke_pct_computed']:.1f}" in row
    assert max(len(line) for line in result.out.splitlines()) <= 80
    # 16 tests: not 118 lines of 4-character columns (the stroke warnings after them)
    assert len(result.out.split("\nwarning: ")[0].splitlines()) < 60
    # in the planning's order: day by day, Day 1 small to large
    assert [n for n in rows if rows[n] == 1] == [9, 8, 1, 7, 11, 10, 13, 12]
    assert list(rows.values()) == sorted(rows.values())


def test_plan_warns_of_a_planned_stroke_far_from_the_models():
    result = invoke("plan", EXAMPLE)
    assert result.exit_code == 0, result.output
    assert result.stderr == ""
    warnings = [" ".join(w.split()) for w in result.out.split("\nwarning: ")[1:]]
    assert warnings == [
        f"Test #{n}: planned initial stroke 76.0 %, model 68.4 % at 81 MW and 66 m gross head "
        "(7.6 points apart, more than 3): check the stroke calibration or the turbine "
        "characteristic before the test" for n in (5, 6)]
    table = result.out.split("\nwarning: ")[0]
    for n in (5, 6):
        assert re.search(rf"^ *{n} .*76\.0/68\.4!", table, re.M)
    assert re.search(r"^ *4 .*79\.0/78\.0(?!!)", table, re.M)  # within 3 points: no mark
    summary = plan_summary(EXAMPLE)
    assert summary["warnings"] == warnings
    places = {t["number"]: (t["planned_day"], t["planned_place"]) for t in summary["tests"]}
    assert [n for n, _ in sorted(places.items(), key=lambda kv: kv[1]) if places[n][0] == 3] \
        == [15, 14, 16, 4, 6, 5]
    assert [t["number"] for t in summary["tests"] if t["stroke_warning"]] == [5, 6]


def test_plan_json_equals_the_library_call():
    result = invoke("plan", EXAMPLE, "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout) == json.loads(json.dumps(rounded(plan_summary(EXAMPLE))))
    assert result.stderr == ""
    assert "99999999" not in result.stdout and not re.search(r"e-1\d", result.stdout)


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
    assert json.loads(result.stdout) == json.loads(json.dumps(rounded(plan_summary(path))))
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
    # a usage error of typer's (exit 2), naming the choices
    result = invoke("run", short_plan(tmp_path), "--source", "lab", "--out", tmp_path / "out")
    assert result.exit_code == 2
    assert "'lab' is not one of 'sim', 'bench'" in " ".join(result.err.replace("│", "").split())
    assert "Traceback" not in result.output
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


def test_demo_refuses_an_existing_folder(tmp_path, monkeypatch):
    monkeypatch.setattr(campaign.cli.demo, "example_plan", lambda: short_plan(tmp_path))
    (tmp_path / "demo").mkdir()
    assert_user_error(invoke("demo", "--out", tmp_path / "demo"), "exists already")


def test_demo_json_is_the_library_result(run_folder, tmp_path, monkeypatch):
    # the demo's own run is test_terminal.py's; here its result, printed as JSON
    plan_path, out, _ = run_folder
    summary = campaign.runner.run_plan(plan_path, out=tmp_path / "sim", tests=[4])
    report = ReportOutput(tmp_path / "sim" / "report.pdf", None, tmp_path / "sim" / "d.md", 9, 7,
                          1.5)
    demo = campaign.report.demo.DemoOutput(tmp_path, plan_path, {"sim": summary},
                                           {"sim": report})
    monkeypatch.setattr(campaign.report.demo, "run_demo", lambda *a, **k: demo)
    result = invoke("demo", "--json")
    assert result.exit_code == 0, result.output
    printed = json.loads(result.stdout)
    assert printed == json.loads(json.dumps(campaign.cli.demo_json(demo)))
    assert printed["runs"]["sim"] == json.loads(json.dumps(campaign.cli.run_json(summary)))
    assert printed["reports"]["sim"]["pages"] == 9
    assert printed["reports"]["sim"]["pdf"] == str(tmp_path / "sim" / "report.pdf")


# ----------------------------------------------------------------- the progress protocol


def record_progress(monkeypatch) -> list:
    """Record every call the library makes to the command line's progress callback."""
    calls = []
    real = campaign.cli.ProgressLine.__call__

    def record(self, stage, done, total, item=""):
        calls.append((stage, done, total, item))
        real(self, stage, done, total, item)

    monkeypatch.setattr(campaign.cli.ProgressLine, "__call__", record)
    return calls


def assert_protocol(calls) -> list[str]:
    """campaign.progress: a stage starts at 0 with its total, keeps it, counts up to it (a
    stage without a count stays at 0); returns the stages in their order."""
    stages = []
    for stage, done, total, item in calls:
        assert isinstance(item, str)
        if not stages or stages[-1][0] != stage:
            assert done == 0, (stage, done, total)
            stages.append((stage, total, []))
        assert total == stages[-1][1], (stage, total)
        stages[-1][2].append(done)
    for stage, total, dones in stages:
        assert dones == sorted(dones), stage
        if total is None:
            assert set(dones) == {0}, stage
        else:
            assert dones[-1] == total, (stage, dones)
    return [stage for stage, _, _ in stages]


def test_run_progress_and_json(tmp_path, monkeypatch):
    calls = record_progress(monkeypatch)
    result = invoke("run", short_plan(tmp_path), "--tests", "1,4", "--out", tmp_path / "o",
                    "--json")
    assert result.exit_code == 0, result.output
    assert result.stderr == ""  # stderr is not a terminal: no progress drawn
    assert assert_protocol(calls) == ["Loading campaign", "Reading the plan", "Simulating",
                                      "Analysis", "Writing the run folder"]
    assert [c[3] for c in calls if c[0] == "Simulating" and c[1] < 2] == [
        "#1 Negative frequency step, power feedback", "#4 Load step +5 %, gate feedback"]
    results = json.loads((tmp_path / "o" / "results.json").read_text())
    assert json.loads(result.stdout)["tests"] == results["tests"]


# ----------------------------------------------------------------- validate


@pytest.fixture(scope="module")
def bench_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cli-bench")
    plan_path = short_plan(folder, numbers=(1, 4))
    result = invoke("run", plan_path, "--source", "bench", "--tests", "1", "--out",
                    folder / "bench")
    assert result.exit_code == 0, result.output
    return folder / "bench"


def test_validate_json_equals_the_library_call(bench_run, monkeypatch):
    calls = record_progress(monkeypatch)
    returned = []
    real = campaign.validation.validate.validate_run

    def validate_run(*args, **kwargs):
        returned.append(real(*args, **kwargs))
        return returned[-1]

    monkeypatch.setattr(campaign.validation.validate, "validate_run", validate_run)
    result = invoke("validate", bench_run, "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout) == json.loads(json.dumps(returned[0]))
    assert json.loads(result.stdout) == json.loads((bench_run / "validation.json").read_text())
    stages = assert_protocol(calls)
    assert stages[:3] == ["Loading campaign", "Reading the run", "Diagnosis: the plan's model"]
    assert stages[-4:] == ["Replays", "Calibration", "Comparison", "Writing"]
    assert [c[3] for c in calls if c[0] == "Replays"] == [
        "the plan's model", "the extended model", "the classical model", ""]


# ----------------------------------------------------------------- report


def test_report_json_equals_the_library_call(run_folder, monkeypatch):
    _, out, _ = run_folder
    calls = record_progress(monkeypatch)
    returned = []
    real = campaign.report.render_report

    def render_report(*args, **kwargs):
        returned.append(real(*args, **kwargs))
        return returned[-1]

    monkeypatch.setattr(campaign.report, "render_report", render_report)
    result = invoke("report", out, "--out", out / "r.pdf", "--json")
    assert result.exit_code == 0, result.output
    printed = json.loads(result.stdout)
    assert printed == {k: str(v) if isinstance(v, Path) else v
                       for k, v in dataclasses.asdict(returned[0]).items()}
    assert printed["pdf"] == str(out / "r.pdf") and (out / "r.pdf").is_file()
    assert assert_protocol(calls) == ["Loading campaign", "Reading the run", "Analysis", "HTML",
                                      "Figures", "Layout", "Writing the PDF"]
    assert [c[2] for c in calls if c[0] == "Figures"][0] == printed["figures"]


def test_planning_json_equals_the_library_call(tmp_path, monkeypatch):
    returned = []
    real = campaign.report.render_planning

    def render_planning(*args, **kwargs):
        returned.append(real(*args, **kwargs))
        return returned[-1]

    monkeypatch.setattr(campaign.report, "render_planning", render_planning)
    result = invoke("plan", short_plan(tmp_path), "--print", tmp_path / "p.pdf", "--json")
    assert result.exit_code == 0, result.output
    printed = json.loads(result.stdout)
    assert printed["pdf"] == str(tmp_path / "p.pdf") and printed["pages"] == returned[0].pages
    assert printed["seconds"] == returned[0].seconds
    assert printed["warnings"] == returned[0].warnings


def test_planning_prints_the_stroke_warnings(tmp_path):
    data = EXAMPLE.read_text().replace("stroke_pct: 79, gross_head_m: 61", "stroke_pct: 70, "
                                       "gross_head_m: 61")
    plan = tmp_path / "plan.yaml"
    plan.write_text(data)
    result = invoke("plan", plan, "--print", tmp_path / "p.pdf")
    assert result.exit_code == 0, result.output
    lines = [" ".join(w.split()) for w in result.out.split("\nwarning: ")[1:]]
    assert [w.split(":")[0] for w in lines] == ["Test #4", "Test #5", "Test #6"]
    assert lines[0].startswith("Test #4: planned initial stroke 70.0 %, model 78.0 % at 81 MW "
                               "and 61 m gross head (8.0 points apart")


# ----------------------------------------------------------------- --help, --version


def test_version():
    result = invoke("--version")
    assert result.exit_code == 0
    assert result.stdout == f"campaign {campaign.__version__}\n"


@pytest.mark.parametrize("command, names", [
    ("plan", ["Usage: campaign plan [OPTIONS] PLAN [PDF]", "--print", "DIR"]),
    ("run", ["Usage: campaign run [OPTIONS] PLAN", "<sim|bench>", "RUN_DIR", "N,N..."]),
    ("validate", ["Usage: campaign validate [OPTIONS] RUN_DIR", "--write-plan", "PLAN"]),
    ("report", ["Usage: campaign report [OPTIONS] RUN_DIR", "PDF", "--json"]),
    ("demo", ["Usage: campaign demo [OPTIONS]", "DIR", "--json"]),
])
def test_help_names_arguments_choices_and_flags(command, names):
    result = invoke(command, "--help")
    assert result.exit_code == 0
    for name in names:
        assert name in result.out, (name, result.out)
    assert "<bool>" not in result.out  # flags are flags
    assert "{" not in result.out  # PLAN, not {plan}
    assert "--json" in result.out  # every command prints its result as JSON on request


def test_main_help_lists_version_not_bool():
    result = invoke("--help")
    assert result.exit_code == 0
    assert "--version" in result.out and "<bool>" not in result.out


# ----------------------------------------------------------------- user text is not markup


MARKUP = ["[/]", "[red]a[/blue]", "[bold]x[/]"]


def markup_plan(data: dict) -> None:
    data["campaign"]["title"] = "Campaign [/] of [red]a[/blue]"
    data["campaign"]["unit"] = "Unit [/]"
    data["tests"][0]["title"] = "Step [red]a[/blue] [/]"
    data["tests"][0]["anticipated"][0]["text"] = "Power [bold]x[/] rises."


def test_markup_in_the_plan_is_printed_as_text(tmp_path):
    plan_path = short_plan(tmp_path, change=markup_plan)
    result = invoke("plan", plan_path)
    assert result.exit_code == 0, result.output
    text = result.out
    assert "Campaign [/] of [red]a[/blue]" in text and "Unit [/]" in text
    assert "[red]a[/blue]" in text.split("Step", 1)[1]
    out = tmp_path / "run [red]a[/blue] [/]"
    result = invoke("run", plan_path, "--tests", "1", "--out", out)
    assert result.exit_code == 0, result.output
    assert "Power [bold]x[/] rises." in " ".join(result.out.split())
    assert f"Run folder: {out}" in result.out.replace("\n", "")


def test_markup_in_report_paths_is_printed_as_text(tmp_path, monkeypatch):
    pdf = tmp_path / "[red]a[/blue]" / "r[/].pdf"
    done = ReportOutput(pdf, pdf.with_suffix(".html"), tmp_path / "[/]discussion.md", 3, 2, 1.0)
    monkeypatch.setattr(campaign.report, "render_report", lambda *a, **k: done)
    result = invoke("report", tmp_path, "--out", pdf)
    assert result.exit_code == 0, result.output
    text = result.out.replace("\n", "")
    assert f"Report: {pdf} (3 pages, 2 figures, 1.0 s)" in text
    assert f"Discussion: {tmp_path / '[/]discussion.md'}" in text


def test_markup_in_an_error_is_printed_as_text(tmp_path):
    missing = tmp_path / "[red]a[/blue]" / "[/].yaml"
    assert_user_error(invoke("plan", missing), str(missing))


# ----------------------------------------------------------------- internal errors


def test_internal_error_is_one_line_naming_its_traceback(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))

    def broken(path):
        raise RuntimeError("boom [/] in the loader")

    monkeypatch.setattr(campaign.plan, "load_plan", broken)
    result = invoke("plan", EXAMPLE)
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output
    lines = result.err.splitlines()
    assert len(lines) == 1, result.err
    m = re.fullmatch(r"internal error: RuntimeError: boom \[/\] in the loader \(a bug in "
                     r"campaign; the traceback is in (.+)\)", lines[0])
    assert m, lines[0]
    written = Path(m[1])
    assert written.parent == tmp_path / "state" / "campaign" / "log"
    text = written.read_text()
    assert "Traceback (most recent call last)" in text and "in broken" in text
    assert text.rstrip().endswith("RuntimeError: boom [/] in the loader")


def test_internal_error_traceback_falls_back_to_the_temporary_folder(tmp_path, monkeypatch):
    (tmp_path / "state").write_text("a file, not a folder")
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    monkeypatch.setattr(campaign.plan, "load_plan", lambda p: 1 / 0)
    result = invoke("plan", EXAMPLE)
    assert result.exit_code == 1
    line = result.err.strip()
    assert line.startswith("internal error: ZeroDivisionError: division by zero")
    assert f"the traceback is in {tmp_path}/internal-error-" in line


def test_keyboard_interrupt_is_one_line_and_exit_130(monkeypatch):
    def interrupted(path):
        raise KeyboardInterrupt

    monkeypatch.setattr(campaign.plan, "load_plan", interrupted)
    result = invoke("plan", EXAMPLE)
    assert result.exit_code == 130
    assert result.err == "interrupted\n"


def test_percentages_never_print_a_negative_zero():
    from campaign.cli import percent

    assert percent(-4e-18) == "0.00 %"
    assert percent(-4e-5, signed=True) == "0.00 %"
    assert percent(0.0022, signed=True) == "+0.22 %"
    assert percent(-0.004, 0) == "0 %"
    assert percent(-0.0151, 1) == "-1.5 %"
