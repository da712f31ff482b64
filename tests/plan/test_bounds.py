"""Every number at each end of its range: the plan loads or gives one PlanError line, and what
it accepts runs through the initial conditions, the simulation and the analysis.

"No command after ``campaign plan`` may fail on a value that ``plan`` accepted": for every
numeric key of the schema (found from the models, so a new key is covered too), the key is
set to its lowest and its highest accepted value in a plan that uses every section. An
accepted plan's tests then go through what ``run`` and ``report`` do with them; the only
error allowed there is a :class:`SimulationError` (an unstable setting the simulation finds),
never another exception.
"""

from __future__ import annotations

import pickle
import time
import types
import typing
import warnings
from collections import Counter

import pytest
import yaml
from pydantic import BaseModel

from campaign.analysis.filters import butterworth_lowpass
from campaign.analysis.results import analyse_test
from campaign.errors import PlanError, SimulationError
from campaign.plan import parse_plan, schema
from campaign.plan.reference import _constraints
from campaign.simulator import initial_conditions, simulate

from .cases import example_text

DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
GLOBAL_TESTS = (1, 5)
"""Tests simulated for a key outside the tests: a frequency step with power feedback (the
governor, servomotor, water and generator) and a closed-loop load step with the PSS."""


def rich_plan(table: bool = False) -> dict:
    """The example with every section in use, each test short enough to simulate quickly."""
    data = yaml.safe_load(example_text())
    data["extensions"] = {
        "servo_dead_time_s": 0.05, "backlash_pu": 0.002, "power_transducer_lag_s": 0.05,
        "frequency_transducer_lag_s": 0.02,
        "elastic_water_column": {"wave_travel_time_s": 0.3, "segments": 6, "rigid_share": 0.1},
        "surge_tank": {"tunnel_length_m": 2000, "tunnel_area_m2": 30, "tank_area_m2": 300,
                       "tunnel_head_loss_m": 0.5},
        "tailwater_rise": {"rise_m_per_m3s": 0.005, "lag_s": 10},
    }
    # any other extension of the registry at its "on" value
    from campaign.model.extensions import REGISTRY

    for e in REGISTRY:
        if e.key not in data["extensions"]:
            on = e.on.model_dump() if hasattr(e.on, "model_dump") else e.on
            data["extensions"][e.key] = on
    data["servo"]["valve_characteristic"] = {"opening_pu": [-1.0, 0.0, 1.0],
                                             "speed_pu_per_s": [-1.0, 0.0, 1.0]}
    data["steady_state"].update(powers_mw=[50, 80], gross_head_m=61)
    data["bench"] = {"pelec_filter_s": 0.02, "pmec_estimator_s": 0.15}
    data["unit"]["water_starting_time_s"] = 1.5
    data["validation"] = {
        "tolerance": {"transient_mae": 0.1, "steady_me": 0.05, "max_error": 0.25,
                      "initial_pu": 0.03},
        "signals": {"TU_pelec": {"transient_mae": 0.15, "min_change": 5.0}}, "filter_hz": 2.0,
        "transient_share": 0.3, "search_step_s": 0.005}
    data["unit"]["power_head_exponent"] = 1.2
    if table:
        data["unit"]["characteristics"] = {"table": {
            "stroke_pct": [0, 30, 60, 100], "flow_m3s": [10, 60, 120, 170],
            "power_mw": [1, 30, 70, 95]}}
    for t in data["tests"]:
        t["duration_s"] = t.get("start_s", 10) + 20
    t1, t2, t3, t4 = (data["tests"][i] for i in range(4))
    t2["recording"].update(window_start_s=0.0, averaging_s=0.01)  # an event of a long file
    t1["panel"] = {"delta_p0_mw": 1.0, "delta_f0_pu": 0.001}
    t1["anticipated"][0]["min"] = -1.0
    t1.update(filter_order=5, filter_cutoff_hz=0.5, setup_min=15)
    t2["disturbance"].update(start_hz=0.1, sweep_duration_s=15)
    t3["disturbance"].update(frequency_hz=0.2, sinus_duration_s=15)
    t4["governor"] = {"kp": 2.5, "ki_per_s": 0.3, "kd_s": 0.2, "derivative_filter_s": 0.1,
                      "permanent_droop_pu": 0.04, "dead_band_pu": 0.0005}
    t4["recording"]["channels"]["gate"].update(scale=1.0, offset=0.0)
    return data


def _numeric(annotation):
    """(is a number or a list of numbers, the item's own constraints) of an annotation."""
    args = typing.get_args(annotation)
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        number, inner = _numeric(args[0])
        return number, {**_constraints(args[1:]), **inner}
    if origin in (typing.Union, types.UnionType):
        for a in args:
            if a is not type(None):
                return _numeric(a)
    if origin is list:
        number, inner = _numeric(args[0])
        return ("list" if number else False), inner
    return (annotation in (int, float)), {}


def _model_of(annotation, value):
    """The model class a (possibly optional, listed or discriminated) annotation holds."""
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is typing.Annotated:
        return _model_of(args[0], value)
    if origin in (typing.Union, types.UnionType):
        models = [a for a in args if isinstance(a, type) and issubclass(a, BaseModel)]
        if len(models) > 1 and isinstance(value, dict):  # the disturbance: by its kind
            for m in models:
                if value.get("kind") in typing.get_args(m.model_fields["kind"].annotation):
                    return m
        return models[0] if models else None
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    return None


def numeric_keys(model, data, path=(), seen=None):
    """One place of every numeric (model, key) in ``data``: (path, field's bounds, is a list)."""
    seen = set() if seen is None else seen
    for name, field in model.model_fields.items():
        if name not in data:
            continue
        value, sub = data[name], path + (name,)
        number, inner = _numeric(field.annotation)
        if number and (model, name) not in seen:
            seen.add((model, name))
            bounds = inner if number == "list" else {**_constraints(field.metadata), **inner}
            yield sub, bounds, number == "list"
            continue
        items = value if isinstance(value, list) else [value]
        annotation = field.annotation
        if typing.get_origin(annotation) is list:
            annotation = typing.get_args(annotation)[0]
        elif typing.get_origin(annotation) is dict and isinstance(value, dict):  # channels
            child = _model_of(typing.get_args(annotation)[1], None)
            for key, item in value.items():
                if child is not None and isinstance(item, dict):
                    yield from numeric_keys(child, item, sub + (key,), seen)
            continue
        elif isinstance(value, list) and typing.get_origin(annotation) in (
                typing.Union, types.UnionType):
            annotation = next(typing.get_args(a)[0] for a in typing.get_args(annotation)
                              if typing.get_origin(a) is list)
        for i, item in enumerate(items):
            child = _model_of(annotation, item)
            if child is not None and isinstance(item, dict):
                where = sub + (i,) if isinstance(value, list) else sub
                yield from numeric_keys(child, item, where, seen)


def _ends(bounds: dict) -> list[float]:
    out = []
    if "ge" in bounds:
        out.append(bounds["ge"])
    elif "gt" in bounds:
        out.append(bounds["gt"] + max(abs(bounds["gt"]) * 1e-6, 1e-9))
    if "le" in bounds:
        out.append(bounds["le"])
    elif "lt" in bounds:
        out.append(bounds["lt"] - max(abs(bounds["lt"]) * 1e-6, 1e-9))
    return out


def _set(data, path, value, listed):
    node = data
    for part in path[:-1]:
        node = node[part]
    if listed:
        node[path[-1]][0] = value
    else:
        node[path[-1]] = value


def _downstream(plan, numbers, outcomes, crashes, what):
    """What ``run`` and ``report`` do with a plan's tests; only SimulationError may stop it."""
    for number in numbers:
        test = plan.test(number)
        try:
            initial_conditions(plan, test)
            result = simulate(plan, test)
        except SimulationError:
            outcomes["SimulationError"] += 1
            continue
        except Exception as exc:  # noqa: BLE001 - the very thing this test looks for
            crashes.append((what, number, f"simulate: {type(exc).__name__}: {exc}"[:300]))
            continue
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # extreme settings: overflow in the figures
                analyse_test(plan, test, result.time_s, result.signals, result.stop_time_s)
                # the report's filtered power (of the sinus test, today)
                butterworth_lowpass(result["TU_pelec"], plan.simulation.sample_rate_hz,
                                    test.filter_cutoff_hz, test.filter_order)
            outcomes["analysed"] += 1
        except Exception as exc:  # noqa: BLE001
            crashes.append((what, number, f"analysis: {type(exc).__name__}: {exc}"[:300]))


@pytest.mark.parametrize("table", [False, True], ids=["polynomial", "table"])
def test_every_number_at_the_ends_of_its_range(table):
    base = rich_plan(table)
    parse_plan(yaml.dump(base, Dumper=DUMPER, sort_keys=False))  # the rich plan itself is valid
    frozen = pickle.dumps(base)
    keys = list(numeric_keys(schema.Plan, base))
    if table:  # the other keys are those of the polynomial plan
        keys = [k for k in keys if k[0][:3] == ("unit", "characteristics", "table")]
    assert len(keys) >= (3 if table else 100)
    outcomes: Counter = Counter()
    crashes: list = []
    began = time.perf_counter()
    for path, bounds, listed in keys:
        for value in _ends(bounds):
            outcomes["variants"] += 1
            data = pickle.loads(frozen)
            _set(data, path, value, listed)
            what = f"{'.'.join(map(str, path))}{'[0]' if listed else ''} = {value!r}"
            try:
                plan = parse_plan(yaml.dump(data, Dumper=DUMPER, sort_keys=False), source="p.yaml")
            except PlanError as exc:
                assert "\n" not in str(exc) and str(exc).startswith("p.yaml:"), (what, str(exc))
                outcomes["PlanError"] += 1
                continue
            outcomes["accepted"] += 1
            own = [data["tests"][path[1]]["number"]] if path[0] == "tests" else GLOBAL_TESTS
            _downstream(plan, own, outcomes, crashes, what)
    print(f"\n{len(keys)} keys at both ends in {time.perf_counter() - began:.1f} s: "
          f"{dict(outcomes)}")
    assert not crashes, f"{len(crashes)} crash(es): {crashes[:6]}"
    # most ends are accepted (the others fail a cross-field check) and run to the analysis
    assert outcomes["accepted"] >= outcomes["variants"] / 3
    assert outcomes["analysed"] >= outcomes["accepted"]


def _all_models(model, out):
    if model not in out:
        out.append(model)
        for field in model.model_fields.values():
            for arg in _flat_args(field.annotation):
                if isinstance(arg, type) and issubclass(arg, BaseModel):
                    _all_models(arg, out)
    return out


def _flat_args(annotation):
    args = typing.get_args(annotation)
    return [annotation] if not args else [x for a in args for x in _flat_args(a)]


def test_the_walk_reaches_every_numeric_key_of_the_schema():
    everywhere = {(m.__name__, name) for m in _all_models(schema.Plan, [])
                  for name, field in m.model_fields.items() if _numeric(field.annotation)[0]}
    found = set()
    for table in (False, True):
        seen: set = set()
        list(numeric_keys(schema.Plan, rich_plan(table), seen=seen))
        found |= {(m.__name__, name) for m, name in seen}
    # the table's other stroke column; the bench's recorded disturbance time (any time in
    # a file: no range, finite only)
    assert everywhere - found == {("TableCharacteristics", "stroke_mm"),
                                  ("Recording", "disturbance_time_s")}
    assert len(everywhere) > 100


def test_every_numeric_key_has_a_range():
    for m in _all_models(schema.Plan, []):
        for name, field in m.model_fields.items():
            number, inner = _numeric(field.annotation)
            bounds = inner if number == "list" else {**_constraints(field.metadata), **inner}
            if number and (m.__name__, name) not in {("Recording", "disturbance_time_s"),
                                                     ("TableCharacteristics", "stroke_pct")}:
                assert len(_ends(bounds)) == 2, (m.__name__, name, bounds)


def _high_head_unit(data: dict) -> dict:
    """A 1950 m, 1 m3/s Pelton-like unit: the largest head over flow a plan takes."""
    data["unit"].update(rated_net_head_m=1950, gross_head_m=1990, rated_flow_m3s=1.0,
                        rated_turbine_power_mw=18.1, rated_mva=20, head_loss_at_rated_flow_m=20,
                        water_starting_time_s=1.0)
    data["unit"].pop("conduits")
    data["tests"] = [t for t in data["tests"] if t["number"] == 1]
    data["tests"][0].update(operating_point={"stroke_pct": 70}, anticipated=[])
    return data


@pytest.mark.parametrize("unit", ["example", "high head"])
def test_validation_hypotheses_at_their_bounds_write_plans_that_load(unit):
    # campaign validate builds extensions with the schema's models and writes the plan with
    # them: the schema's ranges must hold every value a hypothesis can fit
    from campaign.validation.hypotheses import LIBRARY

    data = yaml.safe_load(example_text())
    plan = parse_plan(yaml.dump(_high_head_unit(data) if unit == "high head" else data,
                                Dumper=DUMPER, sort_keys=False))
    for hypothesis in LIBRARY:
        for end in ("lower", "upper"):
            values = {p.name: getattr(p, end) for p in hypothesis.parameters}
            fitted = hypothesis.apply(plan, values)
            text = yaml.dump(fitted.model_dump(exclude_none=True), Dumper=DUMPER, sort_keys=False)
            parse_plan(text, source=f"{hypothesis.name} at its {end} bounds")
