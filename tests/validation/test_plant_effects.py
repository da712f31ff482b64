"""The diagnosis on a plant the model did not produce: the independent plant of tests/plant.

Each case hides one effect (or two, or none, or one outside the library) in the plant, writes
the bench's recordings of the tests that show it (noise, offsets, quantisation, the bench's
channel names in MW / mm / Hz, Test #4 in COMTRADE), writes the plan from the nameplate only
(:mod:`tests.plant.plans`, the net head the bench records mapped: the methodology's "net head
values if available"), runs it on the recordings and validates the run, all through files.
These are the fixed-convention cases of the fleet (:mod:`tests.plant.fleet`), whose
conventions the diagnosis does not know either. A case asserts

* the exact set of causes named (none for the control plant, whose structure differs from the
  model's only in the choices the methodology leaves open, and none for the effect outside
  the library);
* each named cause's parameters within the stated tolerance of the hidden value (the plant's
  parameter read in the model's terms: a servo rate factor as a rate, a backlash in mm as a
  share of the stroke, a wave speed as a travel time...);
* a real gain: the extended model's misfit beyond the noise is at most ``GAIN`` of the plan
  model's.

The tolerances are those the issue sets: dead time 0.05 s; Tw, Te and the surge period
10-15 %; rates, backlash and dead band 25-35 %.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import pytest

from tests.plant.campaign import MODEL_HEAD_LAW, plant_campaign
from tests.plant.params import G, PlantParams

from .campaigns import RECOVERED, TIMINGS

NAMEPLATE = PlantParams()
STROKE_MM = NAMEPLATE.stroke_open_mm - NAMEPLATE.stroke_closed_mm
PENSTOCK_M = NAMEPLATE.conduits[-1].length_m
BASE = (1, 2, 3, 4)

GAIN = 0.6
"""A named cause leaves at most this share of the plan model's misfit beyond the noise (the
cost less the noise floor's)."""


@dataclass(frozen=True)
class Case:
    """A plant with hidden ``effects`` (PlantParams fields), the tests recorded, and what the
    diagnosis must name: hypothesis -> parameter -> (hidden value, tolerance, 'abs'|'rel')."""

    label: str
    effects: dict
    tests: tuple
    expected: dict
    why: str = ""
    xfail: str | None = None
    nameplate: dict | None = None  # settings of plan and plant both (PlantParams fields)


def _tw_tunnel(length_m, area_m2=50.0) -> float:
    return NAMEPLATE.rated_flow_m3s * length_m / area_m2 / (G * NAMEPLATE.rated_head_m)


def _filling(area_m2) -> float:
    return area_m2 * NAMEPLATE.rated_head_m / NAMEPLATE.rated_flow_m3s


def _tw(factor) -> float:
    return NAMEPLATE.tw_s * factor


CASES = (
    Case("dead time", {"servo_dead_time_s": 0.25}, BASE,
         {"servo_dead_time": {"dead_time_s": (0.25, 0.05, "abs")}}),
    Case("opening rate", {"opening_rate_factor": 0.3}, BASE + (23,),
         {"opening_rate_limit": {"opening_rate_pu_per_s": (0.03, 0.30, "rel")}}),
    Case("closing rate", {"closing_rate_factor": 0.32}, BASE + (24,),
         {"closing_rate_limit": {"closing_rate_pu_per_s": (0.04, 0.30, "rel")}}),
    Case("backlash", {"backlash_mm": 0.004 * STROKE_MM}, BASE,
         {"backlash": {"backlash_pu": (0.004, 0.35, "rel")}}),
    Case("dead band", {"frequency_dead_band_pu": 0.0005}, BASE + (21, 22),
         {"frequency_dead_band": {"dead_band_pu": (0.0005, 0.35, "rel")}}),
    Case("water starting time", {"water_inertia_factor": 1.27}, BASE + (25,),
         {"water_starting_time": {"water_starting_time_s": (_tw(1.27), 0.15, "rel")}}),
    Case("elastic penstock", {"penstock_wave_speed_m_s": PENSTOCK_M / 0.3}, BASE,
         {"elastic_water_column": {"wave_travel_time_s": (0.3, 0.15, "rel")}}),
    Case("surge tank", {"tunnel_length_m": 2000.0, "chamber_area_m2": 300.0}, BASE + (26,),
         {"surge_tank": {"period_s": (2 * math.pi * math.sqrt(_tw_tunnel(2000.0)
                                                              * _filling(300.0)), 0.15,
                                      "rel")}}),
    Case("tailwater rise", {"tailwater_rise_m_per_m3s": 0.01, "tailwater_lag_s": 20.0},
         BASE + (26,), {"tailwater_rise": {"rise_m_per_m3s": (0.01, 0.35, "rel")}}),
    Case("power transducer lag", {"power_transducer_lag_s": 0.3}, BASE,
         {"power_transducer_lag": {"lag_s": (0.3, 0.15, "rel")}}),
    Case("frequency measurement delay", {"frequency_delay_s": 0.15}, BASE,
         {"frequency_measurement_delay": {"delay_s": (0.15, 0.05, "abs")}}),
    Case("turbine power", {"power_gain": 0.95}, BASE,
         {"turbine_characteristic": {"power_gain": (0.95, 0.03, "abs")}},
         "5 % less power at every stroke than the model test's table"),
    Case("derivative on the frequency", {"derivative_on": "frequency"}, BASE + (26,),
         {"pid_structure": {"derivative_on_frequency_share": (1.0, 0.15, "abs")}},
         "a strong derivative (Kd 1.5 s, Td 0.6 s on the panel) for the structure to matter",
         nameplate={"kd_s": 1.5, "derivative_filter_s": 0.6}),
    Case("softer grid", {"grid_x_pu": 0.45}, BASE,
         {"grid_connection": {"grid_reactance_pu": (0.45, 0.15, "rel")}},
         "the plan's 0.25 pu: the sweep's electromechanical resonance moves"),
    # two effects at once
    Case("dead time and water starting time",
         {"servo_dead_time_s": 0.25, "water_inertia_factor": 1.27}, BASE + (25,),
         {"servo_dead_time": {"dead_time_s": (0.25, 0.05, "abs")},
          "water_starting_time": {"water_starting_time_s": (_tw(1.27), 0.15, "rel")}},
         "both add phase lag"),
    Case("backlash and opening rate",
         {"backlash_mm": 0.004 * STROKE_MM, "opening_rate_factor": 0.3}, BASE + (23,),
         {"backlash": {"backlash_pu": (0.004, 0.35, "rel")},
          "opening_rate_limit": {"opening_rate_pu_per_s": (0.03, 0.30, "rel")}}),
    Case("surge tank and tailwater rise",
         {"tunnel_length_m": 2000.0, "chamber_area_m2": 300.0,
          "tailwater_rise_m_per_m3s": 0.01, "tailwater_lag_s": 20.0, **MODEL_HEAD_LAW},
         BASE + (26, 27),
         {"surge_tank": {"period_s": (2 * math.pi * math.sqrt(_tw_tunnel(2000.0)
                                                              * _filling(300.0)), 0.15,
                                      "rel")},
          "tailwater_rise": {"rise_m_per_m3s": (0.01, 0.35, "rel")}},
         "both slow: two long steps, so that a held-out test can confirm what only long "
         "records show, and the plan's head law p = h P(q) in the plant: with the default "
         "similarity law the tank's drawdown of several per cent makes the efficiency's head "
         "dependence a third difference, which the tank's fit absorbs in Test #4, and the "
         "tailwater rise (fitted at 0.012) then fails the held-out tests",
         xfail="the surge tank alone is named: beside it, the tailwater rise of two long "
               "steps is fitted right (0.0099 m per m3/s) but, counted on the residual's "
               "effective samples (Satterthwaite), improves the information criterion by "
               "3.3 only (needs 10); a miss, not a wrong cause"),
)

CONTROL = Case("control", {}, BASE, {})
OUTSIDE = Case("stiction (outside the library)", {"stiction_mm": 3.0}, BASE, {})


@pytest.fixture(scope="session")
def plant_of(tmp_path_factory):
    """``plant_of(case)``: the case's plant campaign, recorded, run and validated once."""
    built = {}

    def make(case: Case):
        if case.label not in built:
            folder = tmp_path_factory.mktemp("plant-" + case.label.replace(" ", "_")[:30])
            base = dataclasses.replace(NAMEPLATE, **case.nameplate) if case.nameplate else None
            c = plant_campaign(folder, case.effects, case.tests, base=base, map_head=True)
            TIMINGS[f"plant: {case.label}"[:32]] = {
                "write_s": c.timings.get("record_cpu_s", 0.0), "run_s": c.timings["run_s"],
                "validate_s": c.timings["validate_s"]}
            built[case.label] = c
        return built[case.label]

    return make


def _value(cause: dict, name: str) -> float:
    p = cause["parameters"]
    if name == "period_s":  # the surge tank's mass oscillation
        return 2 * math.pi * math.sqrt(p["tunnel_water_starting_time_s"] * p["tank_filling_time_s"])
    return p[name]


def _summary(v: dict) -> str:
    rows = [f"verdict {v['verdict']}; causes "
            + ", ".join(f"{c['name']} {c['parameters']}" for c in v["causes"])]
    for r in v["ranking"]:
        rows.append(f"  round {r['round']} {r['name']}: kept {r['kept']} "
                    f"{ {k: round(x, 4) for k, x in r['parameters'].items()} } {r['reasons'][:2]}")
    return "\n".join(rows)


def test_the_control_plant_is_adequate_with_no_cause(plant_of):
    v = plant_of(CONTROL).validation
    assert v["verdict"] == "adequate", _summary(v)
    assert v["causes"] == []
    assert all(j["baseline"]["within"] for sigs in v["judgement"].values()
               for j in sigs.values())


@pytest.mark.parametrize("case", [
    pytest.param(c, id=c.label, marks=[pytest.mark.xfail(strict=True, reason=c.xfail)]
                 if c.xfail else []) for c in CASES])
def test_the_hidden_effect_is_named_and_recovered(case, plant_of):
    v = plant_of(case).validation
    named = {c["name"]: c for c in v["causes"]}
    for name, params in case.expected.items():
        for key, (hidden, _, _) in params.items():
            RECOVERED.append((case.label, f"{name}.{key}", hidden,
                              _value(named[name], key) if name in named else None))
    assert set(named) == set(case.expected), _summary(v)
    for name, params in case.expected.items():
        for key, (hidden, tolerance, kind) in params.items():
            got = _value(named[name], key)
            allowed = tolerance * abs(hidden) if kind == "rel" else tolerance
            assert abs(got - hidden) <= allowed, (name, key, got, hidden, _summary(v))
    assert v["verdict"] == "extended"
    noise = v["cost"]["noise"]
    assert v["cost"]["extended"] - noise <= GAIN * (v["cost"]["baseline"] - noise), _summary(v)


def test_an_effect_outside_the_library_names_no_wrong_cause(plant_of):
    v = plant_of(OUTSIDE).validation
    assert v["causes"] == [], _summary(v)
    assert v["verdict"] in ("unexplained", "adequate"), _summary(v)
