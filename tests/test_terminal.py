"""``campaign plan``, ``run``, ``report``, ``demo`` and ``validate`` on an 80-column terminal
(a pseudo-terminal: rich draws its progress line): no line is wider than 80 characters, no
identifier is broken across lines or cut, the progress line shows no unknown total and its
clock runs to the end.

The demo runs the short plan (Tests #1 and #4, 30 s each); ``validate`` uses the demo's bench
run and ``report`` the ``run``'s folder, so that each command runs once.
"""

from __future__ import annotations

import io
import json
import re
import time
from pathlib import Path

import pytest
from plan.cases import leftovers, short_plan
from rich.cells import cell_len
from rich.console import Console
from terminal import Drawn, run_in_terminal

import campaign.cli
from campaign.cli import plan_summary, render_plan, render_run, render_validation

COLUMNS = 80
IDENTIFIER = re.compile(r"[\w./-]*_[\w./-]*")
"""What an identifier looks like in the output: a word with an underscore (``TU_pelec``,
``steady_state_change``, ``opening_rate_pu_per_s``). A broken or cut one leaves a piece that
is none of the known identifiers (``steady_state_c``, ``hange``, ``TU_pe…``)."""


def identifiers(*texts) -> set[str]:
    return {tok for text in texts for tok in IDENTIFIER.findall(str(text))}


def assert_drawn_at_80(drawn, known: set[str]) -> None:
    """Exit 0; every line and progress frame fits in 80 columns; every identifier printed
    outside the progress line is a known one, whole."""
    assert drawn.returncode == 0, drawn.raw[-3000:]
    assert "Traceback" not in drawn.raw
    wide = [s for s in drawn.segments if cell_len(s) > COLUMNS]
    assert not wide, wide
    pieces = identifiers(*drawn.lines) - known
    assert not pieces, (pieces, "\n".join(drawn.lines))
    for frame in drawn.progress:
        assert "None" not in frame, frame  # 0/None: a total not told before the bar started
    assert len({cell_len(f) for f in drawn.progress}) <= 1  # a fixed-width line
    clocks = drawn.clocks()
    assert clocks == sorted(clocks)  # one clock for the whole command


def assert_clock_ran(drawn, stages: list[str]) -> None:
    """The progress line was drawn with each of ``stages``, and its clock ran to the end of
    the command's work (no clock frozen when a stage's count was reached)."""
    frames = "\n".join(drawn.progress)
    for stage in stages:
        assert stage in frames, (stage, frames[-2000:])
    assert drawn.clocks()[-1] >= drawn.seconds - 6, (drawn.clocks()[-1], drawn.seconds)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("terminal")
    short_plan(folder)  # short.yaml: Tests #1 and #4
    return folder


@pytest.fixture(scope="module")
def sim_run(workdir):
    drawn = run_in_terminal(["run", "short.yaml", "--tests", "1,4", "--out", "sim"], workdir)
    return workdir / "sim", drawn


@pytest.fixture(scope="module")
def demo(workdir):
    drawn = run_in_terminal(["demo", "--out", "demo"], workdir,
                            example_plan=workdir / "short.yaml")
    return workdir / "demo", drawn


def run_identifiers(folder) -> tuple[set[str], list[str]]:
    """The identifiers a run's table may print, and its metric(signal) labels."""
    results = json.loads((folder / "results.json").read_text())
    labels = [f"{e['metric']}({e['signal'] or ''})" for r in results["tests"].values()
              for e in r["expectations"] if e.get("metric")]
    return identifiers(json.dumps(results), folder), labels


def test_plan_at_80_columns(workdir):
    drawn = run_in_terminal(["plan", "short.yaml"], workdir)
    summary = plan_summary(workdir / "short.yaml")
    assert_drawn_at_80(drawn, identifiers(json.dumps(summary)))
    header = next(line for line in drawn.lines if line.split()[:3] == ["#", "day", "title"])
    assert "amplitude" in header
    for t in summary["tests"]:
        assert any(t["amplitude"] in line for line in drawn.lines), t["amplitude"]


def test_run_at_80_columns(sim_run):
    folder, drawn = sim_run
    known, labels = run_identifiers(folder)
    assert_drawn_at_80(drawn, known)
    for label in labels:  # each metric whole on one line
        assert any(label in line for line in drawn.lines), label
    assert drawn.lines[-2].startswith("2 tests: ")
    assert drawn.progress, "no progress line on a terminal"
    assert "Simulating" in "\n".join(drawn.progress)


def test_report_at_80_columns(sim_run):
    folder, _ = sim_run
    drawn = run_in_terminal(["report", "sim", "--out", "report.pdf"], folder.parent)
    assert_drawn_at_80(drawn, identifiers(folder.parent))
    assert_clock_ran(drawn, ["Figures", "Layout", "Writing the PDF"])
    assert (folder.parent / "report.pdf").is_file()
    assert drawn.lines[0].startswith("Report: report.pdf (")


def test_demo_at_80_columns_writes_both_runs(demo, workdir):
    out, drawn = demo
    known = set()
    for source in ("sim", "bench"):  # the simulated run and the run on the recordings
        manifest = json.loads((out / source / "manifest.json").read_text())
        assert manifest["source"] == source
        assert [e["number"] for e in manifest["tests"]] == [1, 4]
        assert sorted(p.name for p in (out / source / "tests").iterdir()) == ["1", "4"]
        assert (out / source / "report.pdf").is_file()
        ids, labels = run_identifiers(out / source)
        known |= ids
        for label in labels:
            assert any(label in line for line in drawn.lines), label
    # the demo validates its bench run before the bench report, and prints the verdict
    validation = json.loads((out / "bench" / "validation.json").read_text())
    assert validation["run"] == str(out / "bench") or validation["run"].endswith("demo/bench")
    known |= identifiers(json.dumps(validation))
    # and exports the validated model as HYGOV
    export = json.loads((out / "bench" / "export" / "export.json").read_text())
    assert export["folder"].endswith("demo/bench/export")
    assert {Path(f).name for f in export["files"]} == {"hygov.dyr", "hygov.dyd", "hygov.xml"}
    known |= identifiers(json.dumps(export))
    assert_drawn_at_80(drawn, known | identifiers(workdir))
    assert_clock_ran(drawn, ["sim run: Simulating", "bench validation: Diagnosis",
                             "bench export: ", "bench report: Layout"])
    text = "\n".join(drawn.lines)
    assert f"Verdict: {validation['verdict']}" in text
    exported = " ".join(text[text.index("Exported: "):].split())
    assert exported.startswith("Exported: HYGOV (PSS/E HYGOV, PSLF hygov, CIM GovHydro1),"), \
        exported
    assert "Run folder: demo/sim" in text and "Run folder: demo/bench" in text
    assert "Bench report: demo/bench/report.pdf" in text
    assert sorted(p.name for p in workdir.iterdir() if p.name.startswith((".demo", "demo"))) \
        == ["demo"]
    assert leftovers(out) == ["bench", "sim"]


def test_validate_at_80_columns(demo):
    out, _ = demo
    drawn = run_in_terminal(["validate", "bench", "--tests", "1"], out)
    result = json.loads((out / "bench" / "validation.json").read_text())
    assert_drawn_at_80(drawn, identifiers(json.dumps(result), out))
    assert_clock_ran(drawn, ["Diagnosis", "Calibration"])
    assert drawn.lines[0] == f"Verdict: {result['verdict']}"
    for n, signals in result["change_nrmse"].items():
        for sig in signals:
            assert any(re.match(rf"{n} +{sig} ", line) for line in drawn.lines), (n, sig)


# ----------------------------------------------------------------- any width, in this process


SYNTHETIC_VALIDATION = {
    "run": "bench", "verdict": "extended", "extended_plan": "extended.yaml",
    "findings": ["The plan's model misses TU_pelec in Test #1 by 2.6 % (NRMSE).",
                 "Cause: servo_dead_time (dead_time_s = 0.3004 +/- 0.0016). The gate starts "
                 "moving 0.38 s after the PID output in Tests #1 and #4."],
    "warnings": ["opening_rate_pu_per_s: the tests used (#1, #4) do not identify it; a large "
                 "negative frequency step would"],
    "change_nrmse": {"1": {"TU_pelec": {"baseline": 0.026, "extended": 0.008}},
              "4": {"freq_dev": {"baseline": 0.019, "extended": 0.0003}}},
    "ranking": [
        {"name": "surge_tank", "round": 1, "delta_bic": 392.0, "residual_share_removed": -0.32,
         "cross_validation": "0/0", "kept": False,
         "parameters": {"tunnel_water_starting_time_s": 1.0, "tank_filling_time_s": 3000.0}},
        {"name": "servo_dead_time", "round": 1, "delta_bic": -2313.0,
         "residual_share_removed": 0.91, "cross_validation": "2/2", "kept": True,
         "parameters": {"dead_time_s": 0.3004}},
        {"name": "turbine_characteristic", "round": 2, "delta_bic": -197.0,
         "residual_share_removed": 0.64, "cross_validation": "2/2", "kept": True,
         "parameters": {"flow_gain": 1.001, "power_gain": 1.001}},
    ],
}


def printed(render, data, width: int) -> list[str]:
    out = Console(file=io.StringIO(), width=width, color_system=None)
    render(data, out)
    return out.file.getvalue().splitlines()


@pytest.mark.parametrize("width", [60, 80, 100, 140])
def test_tables_fit_the_width_without_breaking_identifiers(width, sim_run, workdir):
    folder, _ = sim_run
    results = json.loads((folder / "results.json").read_text())
    run = {"folder": "sim", "tests": results["tests"], "skipped": [2]}
    summary = plan_summary(workdir / "short.yaml")
    for render, data, known in [
        (render_plan, summary, identifiers(json.dumps(summary))),
        (render_run, run, run_identifiers(folder)[0]),
        (render_validation, SYNTHETIC_VALIDATION, identifiers(json.dumps(SYNTHETIC_VALIDATION))),
    ]:
        lines = printed(render, data, width)
        assert max(cell_len(line) for line in lines) <= width, (render.__name__, lines)
        assert not identifiers(*lines) - known, (render.__name__, "\n".join(lines))
    lines = printed(render_validation, SYNTHETIC_VALIDATION, width)
    joined = re.sub(r"\s+", "", "".join(lines))  # a parameter may wrap before its '='
    for name, value in (("tunnel_water_starting_time_s", "1"), ("tank_filling_time_s", "3000"),
                        ("dead_time_s", "0.3004"), ("flow_gain", "1.001")):
        assert f"{name}={value}" in joined, (width, "\n".join(lines))  # whole, never cut
    assert "…" not in "".join(lines)


@pytest.mark.parametrize("width", [40, 80, 132])
def test_progress_line_has_a_fixed_width(width, monkeypatch):
    term = Console(file=io.StringIO(), width=width, force_terminal=True, color_system="standard")
    monkeypatch.setattr(campaign.cli.progress, "err_console", term)
    with campaign.cli.ProgressLine() as bar:
        for stage, done, total, item in [
            ("Figures", 0, 3, ""), ("Figures", 1, 3, "Test #1. A caption [/] " * 6),
            ("Layout", 0, None, ""), ("Writing the PDF", 0, None, "24 pages"),
        ]:
            bar(stage, done, total, item)
            time.sleep(0.3)
    frames = Drawn(0, term.file.getvalue(), 1.2).progress
    assert {cell_len(f) for f in frames} == {width - 1}  # the same width in every stage
    text = "\n".join(frames)
    assert "1/3" in text and "…" in text  # the long caption cut, not wrapped
    if width >= 80:
        assert "Layout" in text and "Test #1. A caption [/]" in text
