"""Fuzz the loader with mutated example plans: a valid plan or one clean PlanError line.

The example's YAML tree is mutated (keys deleted, renamed or added, values swapped for
booleans, texts, huge, tiny, negative or non-finite numbers, lists or mappings) and its text
too (duplicated keys, aliases and anchors, deep nesting, unicode and control characters,
cuts). Every outcome must be a ``PlanError`` whose one-line message starts with the file and
the line, or a valid plan on which ``initial_conditions`` works or raises ``SimulationError``:
nothing else, whatever the input.
"""

from __future__ import annotations

import copy
import datetime as dt
import pickle
import re
import time
from collections import Counter

import numpy as np
import yaml

from campaign.errors import PlanError, SimulationError
from campaign.plan import parse_plan
from campaign.simulator import initial_conditions

from .cases import example_text

SEED = 20270308
N_PLANS = 3000
"""Mutated plans per run."""
FUZZ_TESTS = (1, 2, 3, 4, 5, 10, 12)
"""The example's tests the mutated plans keep: one of every kind (step, sweep, sinus, load
step with and without the PSS, frequency ramp, gate ramp), with the anchors the others use.
The other nine repeat their keys, and would make every plan twice as slow to read."""
CLEAN = re.compile(r"^p\.yaml:\d+: \S")
DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)

ODD_VALUES = [
    True, False, None, "yes", "no", "five", "", " ", "1e300", "0x10", "95 MW", "NaN",
    0, -1, 1, 2**64, 10**30, 1e300, -1e300, 1e-300, -1e-300, 5e-324, float("nan"),
    float("inf"), float("-inf"), 0.5, -0.5, 1e6, -1e6, 1e-9,
    [], {}, [1, 2, 3], [True], {"a": 1}, [[[]]], dt.date(2027, 3, 8), dt.date(1, 1, 1),
    "Ünïcødé ☃ 水力", "\u202eevil", "tab\there", "a\x00b", "line\nbreak", "x" * 300,
    "[/b] [red]markup[/red]", "../../../etc/passwd", "/abs/path.csv", "C:\\plan.csv",
]
KEYS = ["kp", "duration_s", "start_s", "rated_mva", "extra", "Kp", "duration_ms", "<<", "",
        "tests", "kind", "metric", "1", "ünï"]


def _nodes(tree, path=()):
    """Every (parent, key, path) of a tree of dicts and lists."""
    out = []
    if isinstance(tree, dict):
        for k in list(tree):
            out.append((tree, k, path + (k,)))
            out.extend(_nodes(tree[k], path + (k,)))
    elif isinstance(tree, list):
        for i in range(len(tree)):
            out.append((tree, i, path + (i,)))
            out.extend(_nodes(tree[i], path + (i,)))
    return out


def _mutate_tree(rng, data) -> str:
    """One to three mutations of the example's tree; return their description."""
    done = []
    for _ in range(int(rng.integers(1, 4))):
        nodes = _nodes(data)
        parent, key, path = nodes[int(rng.integers(len(nodes)))]
        value = parent[key]
        op = rng.choice(["delete", "odd", "scale", "negate", "to_text", "unknown_key",
                         "rename", "duplicate_item", "wrap", "bound"])
        if op == "delete":
            if isinstance(parent, dict):
                del parent[key]
            elif len(parent) > 1:
                parent.pop(key)
        elif op == "odd":
            parent[key] = copy.deepcopy(ODD_VALUES[int(rng.integers(len(ODD_VALUES)))])
        elif op == "scale" and isinstance(value, int | float) and not isinstance(value, bool):
            parent[key] = float(value) * 10.0 ** float(rng.uniform(-12, 12))
        elif op == "negate" and isinstance(value, int | float) and not isinstance(value, bool):
            parent[key] = -value if value else -1e-3
        elif op == "to_text":
            parent[key] = str(value)
        elif op == "unknown_key" and isinstance(value, dict):
            value[KEYS[int(rng.integers(len(KEYS)))]] = ODD_VALUES[int(rng.integers(len(ODD_VALUES)))]
        elif op == "rename" and isinstance(parent, dict) and isinstance(key, str):
            parent[key + "_x" if rng.random() < 0.5 else key.upper()] = parent.pop(key)
        elif op == "duplicate_item" and isinstance(parent, list):
            parent.insert(key, copy.deepcopy(value))
        elif op == "wrap":
            parent[key] = [value] if rng.random() < 0.5 else {"value": value}
        elif op == "bound" and isinstance(value, int | float) and not isinstance(value, bool):
            # the edges of the schema's ranges, where a simulator crash would hide
            parent[key] = float(rng.choice([0.0, 1e-3, 0.01, 0.2, 0.5, 1.0, 2.0, 10.0, 100.0,
                                            2000.0, 10_800.0, -0.2, -0.5, -1.0]))
        done.append(f"{op} {'.'.join(map(str, path))}")
    return "; ".join(done)


def _mutate_text(rng, text: str) -> tuple[str, str]:
    """A mutation of the plan's text: what a parser of trees cannot make."""
    lines = text.splitlines(keepends=True)
    i = int(rng.integers(1, len(lines)))
    op = rng.choice(["duplicate_line", "alias", "anchor_reuse", "merge", "deep", "unicode",
                     "control", "cut", "indent", "bomb", "tab", "document"])
    if op == "duplicate_line":
        lines.insert(i, lines[i])
    elif op == "alias":  # an anchor on a mapping, its alias on another value
        j = next((k for k in range(i, len(lines)) if lines[k].rstrip().endswith(":")), None)
        k = int(rng.integers(1, len(lines)))
        if j is not None and ": " in lines[k]:
            lines[j] = lines[j].rstrip("\n") + " &anchor\n"
            head, _, _ = lines[k].partition(": ")
            lines[k] = head + ": *anchor\n"
    elif op == "anchor_reuse":  # an alias to an anchor not yet defined, or redefined
        if ": " in lines[i]:
            head, _, tail = lines[i].partition(": ")
            lines[i] = head + (": *nowhere\n" if rng.random() < 0.5 else ": &a " + tail)
    elif op == "merge":
        if lines[i].rstrip().endswith(":") and i + 1 < len(lines):
            indent = len(lines[i + 1]) - len(lines[i + 1].lstrip())
            lines.insert(i + 1, " " * indent + "<<: {kp: 3.0, extra: 1}\n")
    elif op == "deep":
        if ": " in lines[i]:
            head, _, _ = lines[i].partition(": ")
            n = int(rng.integers(10, 3000))
            lines[i] = head + ": " + "[" * n + "1" + "]" * n + "\n"
    elif op == "unicode":
        pos = int(rng.integers(len(lines[i])))
        lines[i] = lines[i][:pos] + rng.choice(["é", "水", "☃", "\u202e", "\ufeff", "𝔘",
                                                 "\u2028", "\ud7ff"]) + lines[i][pos:]
    elif op == "control":
        pos = int(rng.integers(len(lines[i])))
        lines[i] = lines[i][:pos] + chr(int(rng.choice([0, 1, 7, 8, 11, 12, 27, 127, 0x85]))) + \
            lines[i][pos:]
    elif op == "cut":
        return "".join(lines)[: int(rng.integers(len(text)))], f"{op} at {i}"
    elif op == "indent":
        lines[i] = " " * int(rng.integers(1, 4)) + lines[i]
    elif op == "bomb":
        levels = int(rng.integers(3, 12))
        bomb = ["lol0: &l0 [x, x, x, x, x, x, x, x, x, x]\n"]
        bomb += [f"lol{k}: &l{k} [" + ", ".join([f"*l{k - 1}"] * 10) + "]\n"
                 for k in range(1, levels)]
        lines[i:i] = bomb if lines[i][:1].isalpha() else []
    elif op == "tab":
        lines[i] = lines[i].replace("  ", "\t", 1)
    elif op == "document":
        lines.insert(i, "---\n" if rng.random() < 0.5 else "...\n")
    return "".join(lines), f"{op} at line {i + 1}"


def _variants(rng, base: dict, base_text: str):
    for n in range(N_PLANS):
        if n % 3 == 2:
            text, what = _mutate_text(rng, base_text)
            yield text, what
            continue
        data = pickle.loads(base)  # a fresh copy of the example's tree
        what = _mutate_tree(rng, data)
        text = yaml.dump(data, Dumper=DUMPER, sort_keys=False, allow_unicode=True)
        if n % 3 == 1:  # both: a tree mutation, then a text mutation
            text, more = _mutate_text(rng, text)
            what += "; " + more
        yield text, what


def fuzz_base_text() -> str:
    """The example's text with only the tests :data:`FUZZ_TESTS` (comments and anchors kept)."""
    head, *blocks = re.split(r"(?m)^(?=  - number: )", example_text())
    keep = [b for b in blocks if int(re.match(r"  - number: (\d+)", b)[1]) in FUZZ_TESTS]
    return head + "".join(keep)


def test_the_fuzz_base_is_a_valid_plan_with_every_kind_of_test():
    plan = parse_plan(fuzz_base_text(), source="p.yaml")
    assert [t.number for t in plan.tests] == list(FUZZ_TESTS)
    assert {t.disturbance.kind for t in plan.tests} == {
        "frequency_step", "frequency_sweep", "sinus", "load_step", "frequency_ramp",
        "gate_ramp"}
    assert any(t.pss for t in plan.tests)


def test_mutated_plans_give_a_plan_or_one_clean_line():
    rng = np.random.default_rng(SEED)
    base_text = fuzz_base_text()
    base = pickle.dumps(yaml.safe_load(base_text))
    outcomes: Counter = Counter()
    messages: Counter = Counter()
    crashes = []
    began, began_cpu = time.perf_counter(), time.process_time()
    _run(rng, base, base_text, outcomes, messages, crashes)
    elapsed, cpu = time.perf_counter() - began, time.process_time() - began_cpu
    print(f"\n{N_PLANS} mutated plans in {elapsed:.1f} s ({cpu:.1f} s of CPU): {dict(outcomes)}")
    print("most frequent error locations:", messages.most_common(8))
    assert not crashes, f"{len(crashes)} crash(es), the first: {crashes[:5]}"
    # the fuzz reaches both sides: errors, and valid plans that run to their initial conditions
    assert outcomes["PlanError"] > N_PLANS / 4
    assert outcomes["valid plan"] > N_PLANS / 20
    assert outcomes["initial conditions"] > 0


def _run(rng, base, base_text, outcomes, messages, crashes):
    for text, what in _variants(rng, base, base_text):
        try:
            plan = parse_plan(text, source="p.yaml")
        except PlanError as exc:
            message = str(exc)
            if "\n" in message or not CLEAN.match(message) or len(message) > 2000:
                crashes.append((what, f"unclean PlanError: {message[:300]!r}"))
            outcomes["PlanError"] += 1
            messages[re.sub(r"^p\.yaml:\d+: ([^:]*): .*$", r"\1", message)[:40]] += 1
            continue
        except Exception as exc:  # noqa: BLE001 - the very thing this test looks for
            crashes.append((what, f"{type(exc).__name__}: {exc}"[:300]))
            continue
        outcomes["valid plan"] += 1
        test = plan.tests[int(rng.integers(len(plan.tests)))]  # a subset: one test per plan
        try:
            initial_conditions(plan, test)
            outcomes["initial conditions"] += 1
        except SimulationError:
            outcomes["SimulationError"] += 1
        except Exception as exc:  # noqa: BLE001
            crashes.append((what, f"initial_conditions: {type(exc).__name__}: {exc}"[:300]))
