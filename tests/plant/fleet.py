"""A fleet of independent plants with random conventions: the diagnosis judged as a test.

Each plant of the fleet is the independent plant (:mod:`tests.plant.unit`) with conventions
drawn at random (:mod:`tests.plant.conventions`), and, in the effect families, one or two of
the library's effects at a magnitude drawn across its plausible range (:data:`EFFECTS`). Its
plan is written from the nameplate only (the manufacturer's Table 1 measured on the unit as it
is, without the effect); every plant records the same campaign (:data:`FLEET_TESTS`), runs it
and validates it. :func:`score` then counts what a statistical test is judged by:

* false discoveries: control plants (no effect) where a cause is named;
* power: effect plants where the hidden cause alone is named;
* wrong causes: effect plants where a cause the plant does not have is named;
* accuracy: the named parameter within the tolerance of its hidden value;
* coverage: the reported 95 % interval (1.96 standard uncertainties) holds the hidden value.

Everything that decides a plant comes from ``(seed, family, index)``: the same three give the
same plant, its recordings and its verdict.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from .bench import write_test_recording
from .conventions import draw_conventions
from .params import G, PlantParams
from .plans import write_plan
from .recorder import Recorder

FLEET_TESTS = (1, 2, 3, 4, 21, 22, 23, 24, 25, 26)
"""The campaign every plant of the fleet records: the example's Tests #1-#4 (shortened) and
the small and large steps, the fast gate-control ramp and the long step of the added tests.
The plan maps the net head (the spiral case's pressure) where the bench records it, in the
CSV files."""

FAMILIES = ("control", "effect", "pair")
NAMEPLATE = PlantParams()
STROKE_MM = NAMEPLATE.stroke_span_mm
PENSTOCK_M = NAMEPLATE.conduits[-1].length_m


def _tw_tunnel(length_m: float, area_m2: float) -> float:
    return NAMEPLATE.rated_flow_m3s * length_m / area_m2 / (G * NAMEPLATE.rated_head_m)


def _filling(area_m2: float) -> float:
    return area_m2 * NAMEPLATE.rated_head_m / NAMEPLATE.rated_flow_m3s


@dataclass(frozen=True)
class Effect:
    """One library effect as the fleet hides it.

    ``draw(rng)`` gives the plant's fields; ``truth(fields, plant)`` the value of the checked
    ``parameter`` in the model's terms; ``tolerance`` is (allowed, 'abs' or 'rel');
    ``smallest`` the smallest magnitude drawn, the least an engineer would act on, in words;
    ``nameplate`` panel settings that plan and plant share for this effect to matter.
    """

    hypothesis: str
    parameter: str
    draw: Callable
    truth: Callable
    tolerance: tuple
    smallest: str
    nameplate: dict = field(default_factory=dict)


def _either(rng, low: tuple, high: tuple) -> float:
    """A draw from one of two ranges (below and above a neutral value), either with equal odds."""
    lo, hi = low if rng.random() < 0.5 else high
    return float(rng.uniform(lo, hi))


def _surge(rng) -> dict:
    return {"tunnel_length_m": float(rng.uniform(1000.0, 3000.0)),
            "chamber_area_m2": float(rng.uniform(150.0, 450.0)), "tunnel_area_m2": 50.0}


def _surge_period(f, plant) -> float:
    return 2 * math.pi * math.sqrt(_tw_tunnel(f["tunnel_length_m"], f["tunnel_area_m2"])
                                   * _filling(f["chamber_area_m2"]))


EFFECTS = {e.hypothesis: e for e in (
    Effect("servo_dead_time", "dead_time_s",
           lambda r: {"servo_dead_time_s": float(r.uniform(0.15, 0.35))},
           lambda f, p: f["servo_dead_time_s"], (0.05, "abs"), "0.15 s"),
    Effect("opening_rate_limit", "opening_rate_pu_per_s",
           lambda r: {"opening_rate_factor": float(r.uniform(0.25, 0.55))},
           lambda f, p: f["opening_rate_factor"] * NAMEPLATE.opening_rate_pu_s, (0.30, "rel"),
           "55 % of the datasheet's rate (0.055 pu/s)"),
    Effect("closing_rate_limit", "closing_rate_pu_per_s",
           lambda r: {"closing_rate_factor": float(r.uniform(0.25, 0.55))},
           lambda f, p: f["closing_rate_factor"] * NAMEPLATE.closing_rate_pu_s, (0.30, "rel"),
           "55 % of the datasheet's rate (0.069 pu/s)"),
    Effect("backlash", "backlash_pu",
           lambda r: {"backlash_mm": float(r.uniform(0.003, 0.01)) * STROKE_MM},
           lambda f, p: f["backlash_mm"] / STROKE_MM, (0.35, "rel"), "0.3 % of the stroke"),
    Effect("frequency_dead_band", "dead_band_pu",
           lambda r: {"frequency_dead_band_pu": float(r.uniform(0.0003, 0.0008))},
           lambda f, p: f["frequency_dead_band_pu"], (0.35, "rel"), "0.0003 pu (18 mHz)"),
    Effect("water_starting_time", "water_starting_time_s",
           lambda r: {"water_inertia_factor": _either(r, (0.65, 0.83), (1.2, 1.5))},
           lambda f, p: NAMEPLATE.tw_s * f["water_inertia_factor"], (0.15, "rel"),
           "20 % above or 17 % below the drawings' Tw"),
    Effect("elastic_water_column", "wave_travel_time_s",
           lambda r: {"penstock_wave_speed_m_s": PENSTOCK_M / float(r.uniform(0.2, 0.5))},
           lambda f, p: PENSTOCK_M / f["penstock_wave_speed_m_s"], (0.15, "rel"),
           "a wave travel time of 0.2 s"),
    Effect("surge_tank", "period_s", _surge, _surge_period, (0.15, "rel"),
           "a mass oscillation of 120 s (tunnel 1000 m, chamber 150 m2)"),
    Effect("tailwater_rise", "rise_m_per_m3s",
           lambda r: {"tailwater_rise_m_per_m3s": float(r.uniform(0.006, 0.02)),
                      "tailwater_lag_s": float(r.uniform(5.0, 30.0))},
           lambda f, p: f["tailwater_rise_m_per_m3s"], (0.35, "rel"), "0.006 m per m3/s"),
    Effect("power_transducer_lag", "lag_s",
           lambda r: {"power_transducer_lag_s": float(r.uniform(0.2, 0.6))},
           lambda f, p: f["power_transducer_lag_s"], (0.15, "rel"), "0.2 s"),
    Effect("frequency_measurement_delay", "delay_s",
           lambda r: {"frequency_delay_s": float(r.uniform(0.1, 0.3))},
           lambda f, p: f["frequency_delay_s"], (0.05, "abs"), "0.1 s"),
    Effect("turbine_characteristic", "power_gain",
           lambda r: {"power_gain": _either(r, (0.92, 0.96), (1.04, 1.08))},
           lambda f, p: f["power_gain"], (0.03, "abs"), "4 % of the power at every stroke"),
    Effect("pid_structure", "derivative_on_frequency_share",
           lambda r: {"derivative_on": "frequency"}, lambda f, p: 1.0, (0.15, "abs"),
           "the whole droop term (Kd 1.5 s, Td 0.6 s on the panel)",
           nameplate={"kd_s": 1.5, "derivative_filter_s": 0.6}),
    Effect("grid_connection", "grid_reactance_pu",
           lambda r: {"grid_x_pu": float(r.uniform(0.4, 0.7))},
           lambda f, p: f["grid_x_pu"], (0.15, "rel"), "0.4 pu (the plan's 0.25)"),
)}
"""The library's effects as the fleet hides them, by hypothesis."""

PAIRS = (("servo_dead_time", "water_starting_time"), ("backlash", "opening_rate_limit"),
         ("power_transducer_lag", "servo_dead_time"), ("elastic_water_column", "backlash"),
         ("frequency_measurement_delay", "turbine_characteristic"),
         ("surge_tank", "frequency_dead_band"), ("grid_connection", "closing_rate_limit"))
"""The two-effect family's pairs, in turn."""


@dataclass
class FleetPlant:
    """One plant of the fleet: its draws and the truth the diagnosis is scored against.

    ``truth`` maps each hidden hypothesis to ``(parameter, value, allowed, kind)``.
    """

    seed: int
    family: str
    index: int
    nameplate: PlantParams
    conventional: PlantParams  # the unit as it is, without the library effect
    plant: PlantParams  # the truth: conventions and effects
    recorder: Recorder
    conventions: dict
    effects: dict  # PlantParams fields of the hidden effects
    truth: dict

    @property
    def label(self) -> str:
        return f"{self.family}-{self.index:03d}" + (
            ":" + "+".join(self.truth) if self.truth else "")


def draw_plant(seed: int, family: str, index: int) -> FleetPlant:
    """The ``index``-th plant of ``family`` for ``seed`` (see the module)."""
    if family not in FAMILIES:
        raise ValueError(f"family {family!r}: expected one of {FAMILIES}")
    rng = np.random.default_rng([seed, FAMILIES.index(family), index])
    if family == "control":
        hidden: tuple = ()
    elif family == "effect":
        names = list(EFFECTS)
        hidden = (names[index % len(names)],)
    else:
        hidden = PAIRS[index % len(PAIRS)]
    panel: dict = {}
    for name in hidden:
        panel.update(EFFECTS[name].nameplate)
    nameplate = dataclasses.replace(NAMEPLATE, **panel)
    conventions, recorder = draw_conventions(rng, nameplate)
    conventional = dataclasses.replace(nameplate, **conventions)
    effects, truth = {}, {}
    for name in hidden:
        e = EFFECTS[name]
        fields = e.draw(rng)
        effects.update(fields)
        truth[name] = (e.parameter, float(e.truth(fields, nameplate)), *e.tolerance)
    plant = dataclasses.replace(conventional, **effects)
    return FleetPlant(seed, family, index, nameplate, conventional, plant, recorder,
                      conventions, effects, truth)


def record_plant(fp: FleetPlant, folder, tests=FLEET_TESTS) -> Path:
    """Write the plant's nameplate plan and its recordings of ``tests``; the plan's path."""
    folder = Path(folder)
    plan_path = write_plan(folder, fp.nameplate, tests=tests, table_from=fp.conventional,
                           map_head=True)
    plan = yaml.safe_load(plan_path.read_text())
    by_number = {t["number"]: t for t in plan["tests"]}
    for n in tests:
        write_test_recording(fp.plant, plan, by_number[n], folder, fp.seed * 100 + n,
                             recorder=fp.recorder)
    return plan_path


def _value(parameters: dict, name: str) -> float:
    if name == "period_s":
        return 2 * math.pi * math.sqrt(parameters["tunnel_water_starting_time_s"]
                                       * parameters["tank_filling_time_s"])
    return float(parameters[name])


def _uncertainty(cause: dict, name: str) -> float:
    u = cause.get("uncertainty") or {}
    if name == "period_s":
        p = cause.get("estimate") or cause["parameters"]
        a, b = p["tunnel_water_starting_time_s"], p["tank_filling_time_s"]
        ua = u.get("tunnel_water_starting_time_s", math.nan)
        ub = u.get("tank_filling_time_s", math.nan)
        # period 2 pi sqrt(a b): relative uncertainty half the quadrature sum (uncorrelated)
        return _value(p, name) * 0.5 * math.hypot(ua / a, ub / b)
    v = u.get(name)
    return float(v) if v is not None else math.nan


def run_plant(seed: int, family: str, index: int, folder, tests=FLEET_TESTS,
              reuse: bool = False) -> dict:
    """Draw, record, run and validate one plant; its outcome (a plain dict, see :func:`score`).

    ``reuse``: validate the run folder ``folder/run`` again if it is there (the recordings
    and the run of the same draw), instead of recording and running the plant anew.
    """
    import shutil

    from campaign.runner import run_plan
    from campaign.validation.validate import validate_run

    fp = draw_plant(seed, family, index)
    folder = Path(folder)
    run_dir = folder / "run"
    t0 = time.perf_counter()
    if reuse and (run_dir / "manifest.json").exists():
        for name in ("validation.json", "validation"):
            target = run_dir / name
            if target.is_dir():
                shutil.rmtree(target)
            elif target.exists():
                target.unlink()
        t1 = t2 = time.perf_counter()
    else:
        plan_path = record_plant(fp, folder, tests)
        t1 = time.perf_counter()
        run_plan(plan_path, run_dir, source="bench", tests=list(tests))
        t2 = time.perf_counter()
    v = validate_run(run_dir, workers=1)
    t3 = time.perf_counter()
    causes = {c["name"]: c for c in v["causes"]}
    checked = {}
    for name, (param, hidden, allowed, kind) in fp.truth.items():
        if name not in causes:
            continue
        # the estimate of the unit's value, conventions accounted for (the model's if none)
        got = _value(causes[name].get("estimate") or causes[name]["parameters"], param)
        unc = _uncertainty(causes[name], param)
        tol = allowed * abs(hidden) if kind == "rel" else allowed
        checked[name] = {"parameter": param, "hidden": hidden, "fitted": got,
                         "uncertainty": unc, "within": abs(got - hidden) <= tol,
                         "covered": bool(math.isfinite(unc) and abs(got - hidden) <= 1.96 * unc)}
    baseline_within = all(j["baseline"]["within"] for sigs in v["judgement"].values()
                          for j in sigs.values())
    return {
        "seed": seed, "family": family, "index": index, "label": fp.label,
        "hidden": sorted(fp.truth), "named": sorted(causes), "verdict": v["verdict"],
        "baseline_within": baseline_within, "checked": checked,
        "causes": {n: {"parameters": c["parameters"], "estimate": c.get("estimate"),
                       "uncertainty": c.get("uncertainty")} for n, c in causes.items()},
        "conventions": {k: (v_ if not isinstance(v_, float) else round(v_, 5))
                        for k, v_ in fp.conventions.items()},
        "effects": fp.effects,
        "timings": {"record_s": t1 - t0, "run_s": t2 - t1, "validate_s": t3 - t2},
    }


def score(outcomes: list[dict]) -> dict:
    """The fleet's figures: false discoveries, power, wrong causes, accuracy and coverage,
    overall and per hypothesis, and the confusion matrix (hidden -> named -> count)."""
    control = [o for o in outcomes if o["family"] == "control"]
    effect = [o for o in outcomes if o["family"] != "control"]
    single = [o for o in effect if o["family"] == "effect"]
    out = {"control": len(control), "effect": len(single),
           "pair": len(effect) - len(single)}
    out["false_discoveries"] = sum(bool(o["named"]) for o in control)
    out["verdict_right"] = sum(o["verdict"] == ("adequate" if o["baseline_within"]
                                                else "unexplained") and not o["named"]
                               for o in control)
    per: dict = {}
    confusion: dict = {}
    for o in effect:
        hidden, named = set(o["hidden"]), set(o["named"])
        key = "+".join(o["hidden"])
        row = per.setdefault(key, {"plants": 0, "alone": 0, "wrong": 0, "within": 0,
                                   "checked": 0, "covered": 0})
        row["plants"] += 1
        row["alone"] += named == hidden
        row["wrong"] += bool(named - hidden)
        for c in o["checked"].values():
            row["checked"] += 1
            row["within"] += c["within"]
            row["covered"] += c["covered"]
        cell = confusion.setdefault(key, {})
        label = "+".join(sorted(named)) or "(none)"
        cell[label] = cell.get(label, 0) + 1
    out["per_hypothesis"] = per
    out["confusion"] = confusion
    # the rates are the one-effect family's; the two-effect family's beside them
    for prefix, keep in (("", lambda k: "+" not in k), ("pair_", lambda k: "+" in k)):
        rows = [r for k, r in per.items() if keep(k)]
        for figure in ("alone", "wrong", "checked", "within", "covered"):
            out[prefix + figure] = sum(r[figure] for r in rows)
    return out


def fleet_job(spec) -> dict:
    """One plant of a fleet as a job of :func:`campaign.validation.fleet.map_jobs`:
    ``spec`` is ``(seed, family, index, folder, reuse)``; a plant that fails is an outcome
    with its ``error`` (the last lines of its traceback), so that one plant never stops the
    fleet."""
    import traceback

    seed, family, index, folder, reuse = spec
    try:
        return run_plant(seed, family, index, folder, reuse=reuse)
    except Exception:  # noqa: BLE001 - a failed plant is counted and shown, not raised
        return {"seed": seed, "family": family, "index": index,
                "label": f"{family}-{index:03d}", "hidden": [], "named": [],
                "error": traceback.format_exc()[-2000:]}
