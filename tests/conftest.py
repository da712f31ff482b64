"""Shared fixtures: the methodology's example plan."""

from pathlib import Path

import pytest

from campaign.plan import load_plan

PLANS = Path(__file__).resolve().parent.parent / "plans"


@pytest.fixture(scope="session")
def example_plan():
    """``plans/example.yaml``: the methodology's example unit and its tests (frozen models)."""
    return load_plan(PLANS / "example.yaml")
