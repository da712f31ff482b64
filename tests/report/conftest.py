"""Shared runs and renders of the report tests.

Renders are slow (seconds), so each run and the main report are made once per session: a
trimmed copy of the example plan with one short test of every kind (`trimmed_run`), and a
tiny run of two tests for the renders that change the discussion or the templates
(`tiny_run_factory`).
"""

from __future__ import annotations

import copy
import shutil
from pathlib import Path

import pytest
import yaml

EXAMPLE = Path(__file__).resolve().parents[2] / "plans" / "example.yaml"


def example_data() -> dict:
    data = yaml.safe_load(EXAMPLE.read_text())
    for t in data["tests"]:
        t.pop("recording", None)
    return data


def trimmed_plan_data() -> dict:
    """One short test of every kind: step, ramp, gate ramp, sweep, sinus, load steps with and
    without the PSS."""
    data = example_data()
    by_number = {t["number"]: t for t in data["tests"]}
    keep = []
    t1 = copy.deepcopy(by_number[1])
    t1["duration_s"] = 60
    keep.append(t1)
    t2 = copy.deepcopy(by_number[2])
    t2["disturbance"].update(start_hz=0.05, sweep_duration_s=100)
    t2["duration_s"] = 115
    keep.append(t2)
    t3 = copy.deepcopy(by_number[3])
    t3["disturbance"]["frequency_hz"] = 0.1
    t3["duration_s"] = 60
    keep.append(t3)
    for n in (4, 5, 6):
        t = copy.deepcopy(by_number[n])
        t["duration_s"] = 40
        keep.append(t)
    t10 = copy.deepcopy(by_number[10])
    t10["duration_s"] = 60
    keep.append(t10)
    t12 = copy.deepcopy(by_number[12])
    t12["duration_s"] = 30
    keep.append(t12)
    data["tests"] = keep
    return data


def write_plan(data: dict, folder: Path, name="plan.yaml") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.fixture(scope="session")
def trimmed_run(tmp_path_factory):
    from campaign.runner import run_plan

    base = tmp_path_factory.mktemp("trimmed")
    plan = write_plan(trimmed_plan_data(), base)
    return run_plan(plan, out=base / "run").folder


@pytest.fixture(scope="session")
def trimmed_report(trimmed_run, tmp_path_factory):
    """The trimmed run's report, rendered once, with its pages' text."""
    from pypdf import PdfReader

    from campaign.report import render_report

    seen = []
    out = render_report(trimmed_run, keep_html=True,
                        progress=lambda stage, done, total, item="": seen.append(
                            (stage, done, total)))
    pages = [p.extract_text() or "" for p in PdfReader(out.pdf).pages]
    return {"out": out, "pages": pages, "progress": seen, "run": trimmed_run}


@pytest.fixture(scope="session")
def tiny_source(tmp_path_factory):
    """A run of two short tests (a step and a gate ramp), without a grid section."""
    from campaign.runner import run_plan

    data = example_data()
    by_number = {t["number"]: t for t in data["tests"]}
    t1 = copy.deepcopy(by_number[1])
    t1["duration_s"] = 30
    t12 = copy.deepcopy(by_number[12])
    t12["duration_s"] = 25
    data["tests"] = [t1, t12]
    del data["grid"]
    base = tmp_path_factory.mktemp("tiny")
    plan = write_plan(data, base)
    return run_plan(plan, out=base / "run").folder


@pytest.fixture
def tiny_run(tiny_source, tmp_path):
    """A fresh copy of the tiny run (each test may write its discussion file)."""
    dest = tmp_path / "run"
    shutil.copytree(tiny_source, dest)
    return dest
