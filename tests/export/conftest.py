"""The export tests' fixtures: a validated bench run of the example (Tests #1 and #4, 30 s
each), made once, and a fresh copy of it per test."""

from __future__ import annotations

import shutil

import pytest
from plan.cases import short_plan
from test_cli import invoke


@pytest.fixture(scope="module")
def validated_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("export-bench")
    plan_path = short_plan(folder, numbers=(1, 4))
    result = invoke("run", plan_path, "--source", "bench", "--out", folder / "bench")
    assert result.exit_code == 0, result.output
    result = invoke("validate", folder / "bench", "--json")
    assert result.exit_code == 0, result.output
    return folder / "bench"


@pytest.fixture
def run_copy(validated_run, tmp_path):
    """A copy of the validated run without its exports."""
    dest = tmp_path / "run"
    shutil.copytree(validated_run, dest, ignore=shutil.ignore_patterns("export*"))
    return dest
