"""Every class of bad input, through the CLI: one line on stderr, exit code 2, nothing written.

For each input a user gives (a plan, a recording, a run folder, a command-line argument),
the classes a careful reviewer tries: missing, empty, wrong type, out of range, huge, bad
encoding, corrupt, missing or extra keys, paths that leave the folder. Each case builds its
input in a temporary folder; the folder's files must be the same after the command (no
half-written run, no partial file, nothing overwritten).

The plan's own bad values (one per key and check) are in ``tests/plan``; this file covers
the files and folders around them, end to end.
"""

from __future__ import annotations

import json
import re
import shutil
import signal
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml
from plan.cases import EXAMPLE, example_text
from typer.testing import CliRunner

from campaign.cli import app

ANSI = re.compile(r"\x1b\[[0-9;]*m")
BENCH = EXAMPLE.parent / "bench"
SECONDS_PER_CASE = 60  # a hang is a failure, not a stuck test suite


def invoke(*args):
    def hung(signum, frame):
        raise TimeoutError(f"campaign {' '.join(map(str, args))}: no answer in "
                           f"{SECONDS_PER_CASE} s")

    old = signal.signal(signal.SIGALRM, hung)
    signal.alarm(SECONDS_PER_CASE)
    try:
        result = CliRunner().invoke(app, [str(a) for a in args])
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    result.err = ANSI.sub("", result.stderr)
    return result


def snapshot(folder: Path) -> dict:
    """Every file under ``folder`` with its size and modification time, and every folder."""
    out = {}
    for p in sorted(folder.rglob("*")):
        st = p.lstat()
        out[str(p.relative_to(folder))] = "folder" if p.is_dir() else (st.st_size,
                                                                       st.st_mtime_ns)
    return out


# ----------------------------------------------------------------- the inputs


def bench_plan_text(tests=(1, 4), change: Callable[[dict], None] | None = None) -> str:
    """The example plan with tests 1 (CSV) and 4 (COMTRADE), 30 s, recordings beside it."""
    data = yaml.safe_load(example_text())
    data["tests"] = [t for t in data["tests"] if t["number"] in tests]
    for t in data["tests"]:
        t["duration_s"] = 30.0
    if change is not None:
        change(data)
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True)


def bench_folder(folder: Path, change=None) -> Path:
    """A plan folder with its bench recordings; returns the plan."""
    (folder / "bench").mkdir(parents=True, exist_ok=True)
    for name in ("test1.csv", "test4.cfg", "test4.dat"):
        shutil.copy(BENCH / name, folder / "bench" / name)
    plan = folder / "plan.yaml"
    plan.write_text(bench_plan_text(change=change), encoding="utf-8")
    return plan


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """A bench run and a simulated run of tests 1 and 4, made once."""
    from campaign.runner import run_plan

    base = tmp_path_factory.mktemp("runs")
    plan = bench_folder(base / "plans")
    return {"bench": run_plan(plan, out=base / "bench", source="bench").folder,
            "sim": run_plan(plan, out=base / "sim", source="sim").folder}


@dataclass(frozen=True)
class Case:
    id: str
    make: Callable[[Path, dict], list]
    """(temporary folder, the shared runs) -> the command's arguments."""
    says: str
    """A regular expression the one line must match."""
    usage: bool = False
    """A usage error of the command line itself (click's), which may take several lines."""


def plan_file(content: bytes | str, command=("plan", "run"), name="plan.yaml"):
    """A plan file, given to ``plan`` and to ``run`` (or to the one command named)."""
    def make(tmp, runs, command=command[0] if isinstance(command, tuple) else command):
        path = tmp / name
        path.write_bytes(content if isinstance(content, bytes) else content.encode())
        return [command, path] + (["--out", tmp / "out"] if command == "run" else [])
    make.commands = command if isinstance(command, tuple) else (command,)
    return make


def recording(edit: Callable[[Path], None], tests=(1, 4)):
    def make(tmp, runs):
        plan = bench_folder(tmp)
        edit(tmp / "bench")
        return ["run", plan, "--source", "bench", "--out", tmp / "out"]
    return make


def csv_edit(change: Callable[[list[str]], list[str]]):
    def edit(bench: Path):
        path = bench / "test1.csv"
        lines = path.read_text().splitlines()
        path.write_text("\n".join(change(lines)) + "\n")
    return edit


def in_run(kind: str, edit: Callable[[Path], None] | None, command="report", extra=()):
    """A copy of a shared run, edited; ``command`` is one command or several (a tuple)."""
    def make(tmp, runs, command=command):
        run = tmp / "run"
        shutil.copytree(runs[kind], run)
        if edit is not None:
            edit(run)
        return [command, run, *[(a(tmp) if callable(a) else a) for a in extra]]
    make.commands = command if isinstance(command, tuple) else (command,)
    return make


BOTH = ("validate", "report")
"""The commands that read a run folder."""


def json_edit(name: str, change):
    def edit(run: Path):
        data = json.loads((run / name).read_text())
        new = change(data)
        (run / name).write_text(json.dumps(new if isinstance(new, list) else data))
    return edit


def billion_laughs(levels=9) -> str:
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for i in range(1, levels):
        prev = f"*a{i - 1}"
        lines.append(f"a{i}: &a{i} [{', '.join([prev] * 9)}]")
    return "\n".join(lines) + "\n" + example_text()


def _huge(tmp, runs):
    path = tmp / "plan.yaml"
    with open(path, "wb") as f:
        f.truncate(60_000_000)  # sparse: no time, no disk
    return ["plan", path]


def _replace(old, new):
    text = example_text()
    assert old in text, old
    return text.replace(old, new, 1)


def _cfg_edit(change):
    def edit(bench: Path):
        path = bench / "test4.cfg"
        lines = path.read_text().splitlines()
        path.write_text("\n".join(change(lines)) + "\n")
    return edit


PLAN_CASES = [
    Case("plan missing", lambda tmp, runs: ["plan", tmp / "nope.yaml"], r"nope.yaml"),
    Case("plan is a folder", lambda tmp, runs: ["plan", tmp], r"folder|directory"),
    Case("plan empty", plan_file(b""), r"plan.yaml"),
    Case("plan is a PNG", plan_file(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(64)),
         r"plan.yaml"),
    Case("plan in Latin-1", plan_file(_replace("title: ", "title: caf\xe9 ").encode("latin-1")),
         r"plan.yaml.*UTF-8"),
    Case("plan is a list", plan_file("- 1\n- 2\n"), r"plan.yaml"),
    Case("plan is a scalar", plan_file("hello\n"), r"plan.yaml"),
    Case("plan 60 MB", _huge, r"plan.yaml: the file is 60,000,000 bytes, more than"),
    Case("plan alias bomb", plan_file(billion_laughs()), r"plan.yaml.*alias"),
    Case("plan nested 10000 deep", plan_file("a: " + "[" * 10000 + "]" * 10000 + "\n"),
         r"plan.yaml"),
    Case("plan with NUL in a title", plan_file(_replace("title: ", "title: a\x00b ")),
         r"plan.yaml"),
    Case("plan boolean for a number", plan_file(_replace("kp: 2.0", "kp: true")),
         r"plan.yaml:\d+: governor.kp: .*number"),
    Case("plan text for a number", plan_file(_replace("kp: 2.0", "kp: 'two'")),
         r"plan.yaml:\d+: governor.kp"),
    Case("plan NaN", plan_file(_replace("kp: 2.0", "kp: .nan")), r"governor.kp"),
    Case("plan infinity", plan_file(_replace("kp: 2.0", "kp: .inf")), r"governor.kp"),
    Case("plan 1e300 s record", plan_file(_replace("duration_s: 300", "duration_s: 1e300")),
         r"duration_s"),
    Case("plan 1e-300 Hz sampling", plan_file(_replace("sample_rate_hz: 100",
                                                       "sample_rate_hz: 1e-300")),
         r"sample_rate_hz"),
    Case("plan position_min -1e300", plan_file(_replace("position_min_pu: 0.0",
                                                        "position_min_pu: -1e300")),
         r"position_min_pu"),
    Case("plan cut-off above Nyquist", plan_file(_replace("duration_s: 300",
                                                          "duration_s: 300\n    filter_cutoff_hz: 80")),
         r"filter_cutoff_hz"),
    Case("plan unknown metric", plan_file(_replace("metric: steady_state_change",
                                                   "metric: steady_state_chnage")),
         r"metric"),
    Case("plan one-sample record", plan_file(_replace("duration_s: 300", "duration_s: 0.01")),
         r"duration_s"),
    Case("plan extra key", plan_file(_replace("kp: 2.0", "kp: 2.0\n  kq: 1")), r"governor.kq"),
    Case("plan 'yes' for a flag", plan_file(_replace("pss: true", "pss: 'yes'")), r"pss"),
]

RECORDING_CASES = [
    Case("recording missing", recording(lambda b: (b / "test1.csv").unlink()), r"test1.csv"),
    Case("recording empty", recording(lambda b: (b / "test1.csv").write_bytes(b"")),
         r"test1.csv"),
    Case("recording is a PNG", recording(lambda b: (b / "test1.csv").write_bytes(
        b"\x89PNG\r\n\x1a\n" + bytes(200))), r"test1.csv"),
    Case("recording text in a channel", recording(csv_edit(
        lambda ls: ls[:50] + [ls[50].replace(ls[50].split(",")[1], "abc", 1)] + ls[51:])),
         r"test1.csv"),
    Case("recording NaN in a channel", recording(csv_edit(
        lambda ls: ls[:50] + [ls[50].replace(ls[50].split(",")[1], "nan", 1)] + ls[51:])),
         r"test1.csv"),
    Case("recording time goes back", recording(csv_edit(
        lambda ls: ls[:60] + [ls[70]] + ls[61:])), r"test1.csv.*time"),
    Case("recording channel missing", recording(csv_edit(
        lambda ls: [ls[0].replace("PID_out", "PID_ou")] + ls[1:])), r"test1.csv.*PID_out"),
    Case("recording cut short", recording(csv_edit(lambda ls: ls[:100])), r"test1.csv"),
    Case("COMTRADE .dat truncated", recording(lambda b: (b / "test4.dat").write_bytes(
        (b / "test4.dat").read_bytes()[:1000])), r"test4"),
    Case("COMTRADE .dat missing", recording(lambda b: (b / "test4.dat").unlink()), r"test4"),
    Case("COMTRADE header garbage", recording(lambda b: (b / "test4.cfg").write_text(
        "garbage\n\x01\x02\n")), r"test4.cfg"),
    Case("COMTRADE huge sample count", recording(_cfg_edit(
        lambda ls: [("100,999999999999" if line.startswith("100,") else line) for line in ls])),
         r"test4"),
    Case("COMTRADE in the wrong encoding", recording(lambda b: (b / "test4.cfg").write_bytes(
        (b / "test4.cfg").read_bytes().replace(b"PID_out", b"PID\xff\xfeout"))), r"test4"),
]


def _plan_broken(run):
    (run / "plan.yaml").write_text("campaign: [")


RUN_CASES = [
    Case("run folder missing", lambda tmp, runs: ["report", tmp / "nope"], r"no such run folder"),
    Case("run folder is a file", lambda tmp, runs: ["validate", runs["bench"] / "plan.yaml"],
         r"no such run folder|not a run folder"),
    Case("run folder empty", lambda tmp, runs: ["validate", tmp], r"not a run folder"),
    Case("manifest is a list", in_run("bench", json_edit("manifest.json", lambda m: [m]),
                                      BOTH), r"manifest.json: expected a JSON object"),
    Case("manifest not JSON", in_run("bench", lambda r: (r / "manifest.json").write_text("{x"),
                                     BOTH),
         r"manifest.json:1: not valid JSON"),
    Case("manifest not UTF-8", in_run("bench", lambda r: (r / "manifest.json").write_bytes(
        b"\xff\xfe{}"), BOTH), r"manifest.json: not UTF-8"),
    Case("manifest test without trace", in_run("bench", json_edit(
        "manifest.json", lambda m: m["tests"][0].pop("trace")), BOTH),
         r"tests\[0\].trace: missing"),
    Case("manifest test number 'x'", in_run("bench", json_edit(
        "manifest.json", lambda m: m["tests"][0].update(number="x")), BOTH),
         r"tests\[0\].number: 'x'"),
    Case("results with a null test", in_run("sim", json_edit(
        "results.json", lambda r: r["tests"].update({"1": None}))), r"results.json: tests.1: null"),
    Case("results with a test missing a key", in_run("sim", json_edit(
        "results.json", lambda r: r["tests"]["1"].update(figures={"step": 3}))),
         r"the run's files do not hold what campaign wrote"),
    Case("trace outside the folder, report", in_run("sim", json_edit(
        "manifest.json", lambda m: m["tests"][0].update(trace="../../outside/fake-trace.csv"))),
         r"leaves the run folder"),
    Case("trace outside the folder, validate", in_run("bench", json_edit(
        "manifest.json", lambda m: m["tests"][0].update(trace="../../outside/fake-trace.csv")),
        "validate"), r"leaves the run folder"),
    Case("trace absolute", in_run("bench", json_edit(
        "manifest.json", lambda m: m["tests"][0].update(trace="/etc/passwd")), BOTH),
         r"absolute path"),
    Case("trace of text", in_run("bench", lambda r: (r / "tests/1/trace.csv").write_text(
        "time_s,gate_pu\n0,a\n1,b\n"), BOTH), r"trace.csv: column 'gate_pu' holds text"),
    Case("trace missing", in_run("bench", lambda r: (r / "tests/1/trace.csv").unlink(),
                                 BOTH), r"trace.csv: no such trace"),
    Case("plan copy broken", in_run("bench", _plan_broken, BOTH), r"plan.yaml:1"),
    Case("validate a simulated run", in_run("sim", None, "validate"), r"needs a bench run"),
    Case("validate a test not in the run", in_run("bench", None, "validate", ["--tests", "2"]),
         r"--tests: #2 not in the run"),
    Case("validate --write-plan over a file", in_run(
        "bench", None, "validate", ["--write-plan", lambda tmp: tmp / "run" / "plan.yaml"]),
         r"--write-plan .*exists already"),
    Case("report --out a plan", in_run("sim", None, "report", [
        "--out", lambda tmp: tmp / "run" / "plan.yaml"]), r"expected a file name ending in .pdf"),
    Case("report --out someone's PDF", in_run("sim", lambda r: (r / "mine.pdf").write_bytes(
        b"%PDF-1.4 mine"), "report", ["--out", lambda tmp: tmp / "run" / "mine.pdf"]),
         r"mine.pdf: exists and is not a report this run made"),
    Case("report --out in a missing folder", in_run("sim", None, "report", [
        "--out", lambda tmp: tmp / "no" / "r.pdf"]), r"no such folder"),
    Case("report --templates missing", in_run("sim", None, "report", [
        "--templates", lambda tmp: tmp / "nope"]), r"--templates .*no such folder"),
    Case("report --templates a file", in_run("sim", None, "report", [
        "--templates", lambda tmp: tmp / "run" / "plan.yaml"]), r"--templates .*not a folder"),
]

ARGUMENT_CASES = [
    Case("--tests not numbers", lambda tmp, runs: ["run", EXAMPLE, "--tests", "a,b", "--out",
                                                   tmp / "out"], r"--tests 'a,b'"),
    Case("--tests empty", lambda tmp, runs: ["run", EXAMPLE, "--tests", ",", "--out",
                                             tmp / "out"], r"--tests"),
    Case("--tests not in the plan", lambda tmp, runs: ["run", EXAMPLE, "--tests", "99",
                                                       "--out", tmp / "out"], r"no test #99"),
    Case("--source unknown", lambda tmp, runs: ["run", EXAMPLE, "--source", "lab", "--out",
                                                tmp / "out"], r"lab", usage=True),
    Case("--out exists", lambda tmp, runs: ["run", EXAMPLE, "--tests", "1", "--out", tmp],
         r"exists already"),
    Case("--out under a file", lambda tmp, runs: (
        (tmp / "file").write_text("x"), ["run", EXAMPLE, "--tests", "1", "--out",
                                         tmp / "file" / "out"])[1], r"cannot create"),
    Case("demo --out exists", lambda tmp, runs: ["demo", "--out", tmp], r"exists already"),
    Case("unknown option", lambda tmp, runs: ["run", EXAMPLE, "--outt", tmp / "x"], r"outt",
         usage=True),
]

CASES = [(case, command) for case in PLAN_CASES + RECORDING_CASES + RUN_CASES + ARGUMENT_CASES
         for command in getattr(case.make, "commands", (None,))]
"""Each case through every command it applies to (a plan through plan and run, a run folder
through validate and report)."""


@pytest.mark.parametrize("case, command", CASES,
                         ids=[f"{c.id}, {m}" if m else c.id for c, m in CASES])
def test_bad_input_is_one_line_and_exit_2(case, command, runs, tmp_path):
    args = case.make(tmp_path, runs) if command is None else case.make(tmp_path, runs, command)
    before = snapshot(tmp_path)
    result = invoke(*args)
    assert result.exit_code == 2, (result.exit_code, result.exception, result.output)
    assert "Traceback" not in result.output
    if result.exception is not None:
        assert isinstance(result.exception, SystemExit), repr(result.exception)
    if case.usage:
        assert re.search(case.says, result.err), result.err
    else:
        lines = result.err.splitlines()
        assert len(lines) == 1, result.err
        assert lines[0].startswith("error: "), lines[0]
        assert re.search(case.says, lines[0]), lines[0]
    assert snapshot(tmp_path) == before, "the command changed its inputs or left files behind"
