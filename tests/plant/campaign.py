"""A bench campaign played by the independent plant: plan, recordings, run, validation.

:func:`write_plant_recordings` writes the nameplate plan and the recordings of the chosen
tests with the plant's hidden ``effects`` (field name of :class:`PlantParams` -> value), and
stops there (to develop the validation against them). :func:`plant_campaign` also runs the
plan on the recordings (``source='bench'``) and validates the run.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from .bench import write_test_recording
from .params import PlantParams
from .plans import write_plan

BASE_TESTS = (1, 2, 3, 4)

MODEL_HEAD_LAW = {"head_law": "flow"}
"""The one plant choice that the diagnosis reads as a difference: with the default
``head_law='similarity'`` the efficiency follows the unit discharge ``Q / sqrt(H)``, which
changes the power's head sensitivity (the water hammer) even at rated head; the plan's model
takes ``p = h P(q)``. Measured on Tests #1-#4 (seed 1000): the control campaign's verdict is
``unexplained`` with the default and ``adequate`` with these effects. Add them to a case's
effects to test an effect alone."""


def plant_with(effects: dict | None, base: PlantParams | None = None) -> PlantParams:
    """The plant with its hidden effects: ``effects`` maps PlantParams fields to values."""
    base = base or PlantParams()
    effects = dict(effects or {})
    unknown = set(effects) - {f.name for f in dataclasses.fields(PlantParams)}
    if unknown:
        raise KeyError(f"no plant parameter {sorted(unknown)}")
    return dataclasses.replace(base, **effects)


@dataclass
class PlantCampaign:
    """A campaign recorded from the plant, its run and its validation."""

    folder: Path
    plan_path: Path
    plant: PlantParams  # the truth, effects included
    effects: dict
    tests: list
    recordings: list
    run_dir: Path | None = None
    validation: dict | None = None
    extended_plan: Path | None = None
    timings: dict = field(default_factory=dict)


def write_plant_recordings(folder, effects: dict | None = None, tests=BASE_TESTS, seed: int = 1000,
                           base: PlantParams | None = None, quiet: bool = False,
                           map_head: bool = False) -> PlantCampaign:
    """Write ``folder/plan.yaml`` (nameplate) and the chosen tests' recordings (no run).

    Test #N's noise has the seed ``seed + N``: the same noise in every case. ``quiet``: no
    noise, offsets or quantisation. ``base``: the nameplate plant (the default's if None).
    ``map_head``: the plan maps the net head the bench records (see
    :func:`tests.plant.plans.campaign_tests`).
    """
    folder = Path(folder)
    nameplate = base or PlantParams()
    truth = plant_with(effects, nameplate)
    t0 = time.process_time()
    plan_path = write_plan(folder, nameplate, map_head=map_head)
    plan = yaml.safe_load(plan_path.read_text())
    by_number = {t["number"]: t for t in plan["tests"]}
    written = []
    for n in tests:
        written += write_test_recording(truth, plan, by_number[n], folder, seed + n, quiet)
    return PlantCampaign(folder, plan_path, truth, dict(effects or {}), list(tests), written,
                         timings={"record_cpu_s": time.process_time() - t0})


def plant_campaign(folder, effects: dict | None = None, tests=BASE_TESTS, seed: int = 1000,
                   workers: int = 2, validate: bool = True, quiet: bool = False,
                   base: PlantParams | None = None, map_head: bool = False) -> PlantCampaign:
    """Record the tests from the plant, run the plan on them and validate the run."""
    from campaign.runner import run_plan

    c = write_plant_recordings(folder, effects, tests, seed, base=base, quiet=quiet,
                               map_head=map_head)
    t1 = time.perf_counter()
    c.run_dir = c.folder / "run"
    run_plan(c.plan_path, c.run_dir, source="bench", tests=list(tests))
    t2 = time.perf_counter()
    c.timings["run_s"] = t2 - t1
    if validate:
        from campaign.validation.validate import validate_run

        c.extended_plan = c.folder / "extended.yaml"
        c.validation = validate_run(c.run_dir, write_plan=c.extended_plan, workers=workers)
        c.timings["validate_s"] = time.perf_counter() - t2
    return c
