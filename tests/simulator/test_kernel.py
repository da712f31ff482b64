"""The generated loop: every extension is called where it acts, every slot is filled, and the
benchmark's C loop names only slots the kernel has."""

import dataclasses
import re
from pathlib import Path

import pytest

from campaign.model.extensions import REGISTRY
from campaign.simulator import core
from campaign.simulator.kernel import BASE_SLOTS, LAYOUT, SLOTS, source

ROOT = Path(__file__).resolve().parents[2]


def test_every_extension_function_is_called_once_in_the_generated_loop():
    text = source()
    compile(text, "<loop>", "exec")
    for i, ext in enumerate(REGISTRY):
        for role in ext.functions:
            assert text.count(f"x{i}_{role}(") == 1, (ext.key, role)


def test_the_layout_gives_each_extension_its_slots_after_the_baselines():
    assert LAYOUT[0][0] == len(BASE_SLOTS)
    for (first, end), ext in zip(LAYOUT, REGISTRY, strict=True):
        assert SLOTS[first:end] == ext.slots
    assert LAYOUT[-1][1] == len(SLOTS) == len(set(SLOTS))


def test_an_extension_that_leaves_a_slot_unfilled_is_an_error(example_plan, monkeypatch):
    broken = tuple(dataclasses.replace(e, pack=lambda value, k: ()) if e.key == "backlash_pu"
                   else e for e in REGISTRY)
    monkeypatch.setattr(core, "REGISTRY", broken)
    with pytest.raises(RuntimeError, match=r"backlash_pu: pack\(\) gave 0 values"):
        core.build_setup(example_plan, example_plan.test(1))


def test_every_slot_is_filled_for_every_test(example_plan):
    import numpy as np

    for test in example_plan.tests:
        assert np.all(np.isfinite(core.build_setup(example_plan, test).p)), test.number


def test_the_c_loops_parameter_names_are_slots_of_the_kernel():
    text = (ROOT / "benchmarks" / "bare_loop.c").read_text()
    names = [n.strip() for n in re.search(r"enum \{([^}]*N_PARAMS)\s*\}", text).group(1).split(",")]
    assert set(names[:-1]) <= set(SLOTS)
