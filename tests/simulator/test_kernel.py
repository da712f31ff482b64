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


def test_scalar_states_are_a_tuple_of_locals_that_every_call_gives_back():
    text = source()
    scalar = [i for i, e in enumerate(REGISTRY) if e.scalars]
    assert {REGISTRY[i].key for i in scalar} >= {"backlash_pu", "surge_tank", "tailwater_rise",
                                                   "power_transducer_lag_s",
                                                   "frequency_transducer_lag_s"}
    for i in scalar:
        n = len(REGISTRY[i].scalars)
        items = ", ".join(f"xs[xoff[{i}]{f' + {j}' if j else ''}]" for j in range(n))
        assert f"es{i} = ({items}, )" in text, REGISTRY[i].key
        assert f"xs[xoff[{i}]:" not in text
        for role in set(REGISTRY[i].functions) - {"active", "output"}:
            assert re.search(rf"es{i}(, \w+)? = x{i}_{role}\(", text), (REGISTRY[i].key, role)
    # ring buffers and segments stay arrays, changed in place
    for i, e in enumerate(REGISTRY):
        if not e.scalars:
            assert f"es{i} = xs[xoff[{i}]:xoff[{i + 1}]]" in text, e.key


def test_an_initial_state_without_one_value_per_scalar_is_an_error(example_plan, monkeypatch):
    import numpy as np

    broken = tuple(dataclasses.replace(e, initial_state=lambda packed, k: np.zeros(2))
                   if e.key == "backlash_pu" else e for e in REGISTRY)
    monkeypatch.setattr(core, "REGISTRY", broken)
    with pytest.raises(RuntimeError, match=r"backlash_pu: initial_state\(\) gave 2 values"):
        core.build_setup(example_plan, example_plan.test(1))


def test_the_head_exponents_power_is_guarded_in_the_loop():
    # without the test on the exponent, the compiler computed h ** 1 at every step
    assert re.search(r"if head_exp != 1\.0:\n\s+factor = head_power_factor\(head, head_exp\)",
                     source())
