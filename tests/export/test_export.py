"""``campaign export`` on a validated bench run of the example (Tests #1 and #4, 30 s each,
through typer's CliRunner): every format written and read back, the table and verdict
printed, ``--json`` equal to ``export.json``, an earlier export never replaced, the progress
protocol kept; and every class of bad input one line and exit code 2."""

from __future__ import annotations

import json

import pytest
import yaml
from test_cli import assert_protocol, assert_user_error, invoke, record_progress

from campaign.export import formats


def test_export_hygov_writes_every_format(run_copy, monkeypatch):
    calls = record_progress(monkeypatch)
    result = invoke("export", run_copy, "--model", "hygov", "--json")
    assert result.exit_code == 0, result.output
    printed = json.loads(result.stdout)
    folder = run_copy / "export"
    assert json.loads((folder / "export.json").read_text())["parameters"] == \
        printed["parameters"]
    assert sorted(p.name for p in folder.iterdir()) == [
        "1.csv", "4.csv", "export.json", "hygov.dyd", "hygov.dyr", "hygov.xml"]
    # each file read back gives the table's values, as the program reads them
    for program, ext in (("psse", ".dyr"), ("pslf", ".dyd"), ("cim", ".xml")):
        values = formats.read_file(folder / f"hygov{ext}", program)[0]["values"]
        for row in printed["parameters"]:
            assert values[row["name"]] == row["programs"][program]["value"], (program, row)
    at = next(r for r in printed["parameters"] if r["name"] == "At")
    assert at["programs"]["psse"]["value"] == pytest.approx(0.95 * at["value"], rel=1e-5)
    assert "machine base 100 MVA" in (folder / "hygov.dyr").read_text()
    assert "mwcap=95" in (folder / "hygov.dyd").read_text()
    # every test and compared signal judged, the verdict explained where it fails
    assert set(printed["tests"]) == {"1", "4"}
    assert set(printed["tests"]["4"]) == {"pid_out", "gate", "TU_pelec", "freq_dev"}
    for f in printed["failures"]:
        assert f["reasons"], f
    stages = assert_protocol(calls)
    assert "Fitting HYGOV" in stages and stages[-1] == "Writing"


def test_export_terminal_and_numbering(run_copy):
    first = invoke("export", run_copy, "--model", "wpidhy")
    assert first.exit_code == 0, first.output
    assert "Parameters as the programs read them" in first.out
    assert "IEC 61400-27-2 windowed errors" in first.out and "Verdict:" in first.out
    assert sorted(p.name for p in (run_copy / "export").iterdir())[-2:] == [
        "wpidhy.dyr", "wpidhy.xml"]
    second = invoke("export", run_copy, "--model", "wpidhy", "--format", "cim")
    assert second.exit_code == 0, second.output
    assert (run_copy / "export-2" / "wpidhy.xml").is_file()
    assert str(run_copy / "export-2") in second.out.replace("\n", "")


def test_export_out_file(run_copy, tmp_path):
    out = tmp_path / "unit.dyr"
    result = invoke("export", run_copy, "--model", "hygov", "--format", "psse", "--out", out)
    assert result.exit_code == 0, result.output
    assert formats.read_file(out, "psse")[0]["model"] == "HYGOV"
    again = invoke("export", run_copy, "--model", "hygov", "--format", "psse", "--out", out)
    assert_user_error(again, "--out", "exists already")


@pytest.mark.parametrize(("args", "parts"), [
    (["--model", "ieeeg3"], ["--model ieeeg3", "unknown", "hygov, wpidhy"]),
    (["--model", "hygov", "--format", "psse33"], ["--format psse33", "psse, pslf, cim, all"]),
    (["--model", "wpidhy", "--format", "pslf"], ["--format pslf", "WPIDHY"]),
    (["--model", "hygov", "--out", "x.dyr"], ["--out FILE", "one --format"]),
])
def test_bad_model_or_format(run_copy, args, parts):
    assert_user_error(invoke("export", run_copy, *args), *parts)
    assert not (run_copy / "export").exists()


def test_a_run_without_validation(run_copy):
    (run_copy / "validation.json").unlink()
    assert_user_error(invoke("export", run_copy, "--model", "hygov"), "no validation.json",
                      "campaign validate")


def test_limits_that_cannot_be_met(run_copy):
    path = run_copy / "plan.yaml"
    data = yaml.safe_load(path.read_text())
    data["servo"]["opening_rate_pu_per_s"] = data["servo"]["closing_rate_pu_per_s"] = 5.0
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    assert_user_error(invoke("export", run_copy, "--model", "hygov"), "VELM = 5",
                      "limits that cannot be met")


def test_not_a_run_folder(tmp_path):
    assert_user_error(invoke("export", tmp_path / "nothing", "--model", "hygov"),
                      "no such run folder")


def test_help_names_the_choices():
    result = invoke("export", "--help")
    assert result.exit_code == 0
    for word in ("RUN_DIR", "--model", "--format", "--out", "hygov", "wpidhy", "cim"):
        assert word in result.out, word


def test_the_report_chapter(run_copy):
    """The "Exported model" chapter: absent without an export; with one, the parameter table
    as the programs read it, every test's errors and an overlay per compared signal."""
    from campaign.report.chapters.exported import exported_chapter
    from campaign.report.chapters.figure_list import FigureList
    from campaign.run_folder import open_run

    run = open_run(run_copy)
    assert exported_chapter(run, FigureList()) is None
    assert invoke("export", run_copy, "--model", "hygov").exit_code == 0
    figures = FigureList()
    chapter = exported_chapter(run, figures)
    assert chapter["model"] == "HYGOV" and chapter["folder"] == "export"
    at = next(row for row in chapter["params"] if row[0].startswith("Turbine gain"))
    assert at[2:4] == ["At", at[3]] and float(at[3]) > 0  # the PSS/E CON and its value
    assert {row[0] for row in chapter["errors"]} == {"#1", "#4"}
    # test #1 open loop: gate and power; test #4 closed loop: frequency too
    assert [j.id for j in figures.jobs] == ["fig-exp-t1-gate", "fig-exp-t1-tu_pelec",
                                           "fig-exp-t4-freq_dev", "fig-exp-t4-gate",
                                           "fig-exp-t4-tu_pelec"]
    for f in chapter["failures"]:
        assert f["why"][:1].isupper()
