"""The plan's models: Equation 1, the stroke calibration, defaults and each validator's message."""

from __future__ import annotations

import pytest
import yaml
from numpy.testing import assert_allclose
from pydantic import ValidationError

from campaign.errors import PlanError
from campaign.model.hydraulics import G_M_S2
from campaign.plan import load_plan, parse_plan, schema

from .cases import EXAMPLE, TABLE_MM, characteristics, example_text, replace


@pytest.fixture(scope="module")
def example():
    return load_plan(EXAMPLE)


def unit_data(**changes):
    data = yaml.safe_load(example_text())["unit"]
    data.update(changes)
    return {k: v for k, v in data.items() if v is not None}


# ----------------------------------------------------------------- unit


def test_tw_by_equation_1_from_the_conduits(example):
    # Tw = Qr / (g Hr) sum(L / S): 170 m3/s, 60 m, intake 30 m / 60 m2, penstock 180 m / 38.5 m2
    expected = 170.0 / (G_M_S2 * 60.0) * (30.0 / 60.0 + 180.0 / 38.5)
    assert example.unit.water_starting_time_s is None
    assert_allclose(example.unit.tw_s, expected, rtol=1e-12)
    assert_allclose(example.unit.tw_s, 1.4947, atol=1e-4)  # the example's "Tw = 1.50 s"


def test_stated_tw_wins_over_the_conduits():
    unit = schema.Unit.model_validate(unit_data(water_starting_time_s=1.2))
    assert unit.tw_s == 1.2


def test_stated_tw_without_conduits():
    unit = schema.Unit.model_validate(unit_data(water_starting_time_s=2.5, conduits=None))
    assert unit.conduits is None
    assert unit.tw_s == 2.5


def test_no_tw_and_no_conduits():
    with pytest.raises(ValidationError, match=r"water_starting_time_s: missing, and no conduits"):
        schema.Unit.model_validate(unit_data(conduits=None))
    with pytest.raises(ValidationError, match=r"water_starting_time_s: missing, and no conduits"):
        schema.Unit.model_validate(unit_data(conduits=[]))


def test_stroke_calibration(example):
    u = example.unit
    assert_allclose(u.stroke_pu([12.0, 262.0, 512.0]), [0.0, 0.5, 1.0])
    assert_allclose(u.stroke_mm([0.0, 0.5, 1.0]), [12.0, 262.0, 512.0])


def test_table_in_mm_inside_the_calibration_loads():
    text = characteristics(TABLE_MM.replace("[0, 150", "[12, 150"))(example_text())
    table = parse_plan(text).unit.characteristics.table
    assert table.stroke_mm == [12.0, 150.0, 300.0, 512.0]
    assert table.stroke_pct is None


def test_table_at_the_calibration_ends_in_pct_loads():
    block = TABLE_MM.replace("stroke_mm: [0, 150, 300, 512]", "stroke_pct: [0, 30, 60, 100]")
    table = parse_plan(characteristics(block)(example_text())).unit.characteristics.table
    assert table.stroke_pct == [0.0, 30.0, 60.0, 100.0]


@pytest.mark.parametrize(
    "table, message",
    [
        ({"stroke_mm": [1, 2, 3], "stroke_pct": [1, 2, 3]}, r"got both of stroke_mm and stroke_pct"),
        ({}, r"got neither of stroke_mm and stroke_pct; expected exactly one of stroke_mm \[mm\]"),
        ({"stroke_pct": [1, 2]}, r"got 2 stroke_pct, 3 flow_m3s and 3 power_mw rows; expected the "
                                 r"same number of rows, at least 3"),
        ({"stroke_pct": [1, 2, -3]}, r"stroke_pct: \[-3.0\] outside the stroke calibration"),
        ({"stroke_pct": [1, 2, 2]}, r"stroke_pct: row 3 \(2\) is not above row 2 \(2\)"),
        ({"stroke_pct": [1, 2, 3], "power_mw": [5, 4, 6]}, r"power_mw: row 2 \(4\) is not above"),
    ],
)
def test_table_checks(table, message):
    data = {"flow_m3s": [1, 2, 3], "power_mw": [1, 2, 3]} | table
    with pytest.raises(ValidationError, match=message):
        schema.TableCharacteristics.model_validate(data)


def test_characteristics_need_exactly_one_form():
    poly = {"flow_vs_stroke": [1, 0], "power_vs_flow": [1, 0]}
    table = {"stroke_pct": [0, 50, 100], "flow_m3s": [1, 2, 3], "power_mw": [1, 2, 3]}
    with pytest.raises(ValidationError, match=r"got neither of 'polynomial' and 'table'"):
        schema.Characteristics.model_validate({})
    with pytest.raises(ValidationError, match=r"got both of 'polynomial' and 'table'"):
        schema.Characteristics.model_validate({"polynomial": poly, "table": table})


def test_unit_checks():
    with pytest.raises(ValidationError, match=r"stroke_open_mm: 12\.5 mm is within 1 mm of "
                       r"stroke_closed_mm \(12 mm\); expected the strokes of the open and the closed "
                       r"gate to differ by at least 1 mm"):
        schema.Unit.model_validate(unit_data(stroke_open_mm=12.5))
    with pytest.raises(
        ValidationError, match=r"gross_head_m: 2 m is not above head_loss_at_rated_flow_m \(2 m\)"
    ):
        schema.Unit.model_validate(unit_data(gross_head_m=2.0))


REVERSED = {"stroke_closed_mm": 512.0, "stroke_open_mm": 12.0}


def table_unit(stroke_mm, **changes):
    table = {"stroke_mm": stroke_mm, "flow_m3s": [10, 90, 170], "power_mw": [1, 50, 95]}
    return unit_data(characteristics={"table": table}, **changes)


def test_table_rows_from_closed_to_open():
    with pytest.raises(ValidationError, match=r"characteristics\.table\.stroke_mm: the rows run "
                       r"from the open to the closed gate \(stroke_closed_mm 12 mm, stroke_open_mm "
                       r"512 mm\); expected rows from the closed to the open gate"):
        schema.Unit.model_validate(table_unit([512, 300, 12]))
    with pytest.raises(ValidationError, match=r"the rows run from the open to the closed gate"):
        schema.Unit.model_validate(table_unit([12, 300, 512], **REVERSED))
    with pytest.raises(ValidationError, match=r"stroke_mm: \[12\.0, 300\.0, 200\.0\] is not in "
                       r"order; expected strokes that move strictly from the closed to the open"):
        schema.Unit.model_validate(table_unit([12, 300, 200]))


def test_reversed_calibration_table_in_mm():
    unit = schema.Unit.model_validate(table_unit([512, 300, 12], **REVERSED))
    assert_allclose(unit.stroke_pu(unit.characteristics.table.stroke_mm), [0.0, 0.424, 1.0])
    with pytest.raises(ValidationError, match=r"characteristics\.table\.stroke_mm: \[600\.0\] "
                       r"outside the stroke calibration; expected strokes from stroke_closed_mm "
                       r"\(512 mm\) to stroke_open_mm \(12 mm\)"):
        schema.Unit.model_validate(table_unit([600, 300, 12], **REVERSED))


# ----------------------------------------------------------------- other sections


@pytest.mark.parametrize(
    "model, data, message",
    [
        (schema.Governor, {"kp": 1, "ki_per_s": 0.1, "permanent_droop_pu": 0.05,
                           "output_min_pu": 1.0, "output_max_pu": 0.5},
         r"output_max_pu: 0.5 is not above output_min_pu \(1\)"),
        (schema.Servo, {"valve_gain_per_s": 8, "opening_rate_pu_per_s": 0.1,
                        "closing_rate_pu_per_s": 0.1, "position_max_pu": 0.0},
         r"position_max_pu: 0 is not above position_min_pu \(0\)"),
        (schema.ValveCharacteristic, {"opening_pu": [0, 1], "speed_pu_per_s": [0]},
         r"got 2 opening_pu and 1 speed_pu_per_s values; expected the same number, at least 2"),
        (schema.ValveCharacteristic, {"opening_pu": [0, 0], "speed_pu_per_s": [0, 1]},
         r"opening_pu: \[0\.0, 0\.0\] does not increase"),
        (schema.ValveCharacteristic, {"opening_pu": [0, 1], "speed_pu_per_s": [1, 0]},
         r"speed_pu_per_s: \[1\.0, 0\.0\] decreases"),
        (schema.Island, {"freq_dev_min_pu": 0.01},
         r"got freq_dev_min_pu 0.01 and freq_dev_max_pu 0.05; expected freq_dev_min_pu < 0 <"),
        (schema.Simulation, {"step_s": 0.003},
         r"step_s: 0.003 s gives 3.33333 steps per sample at sample_rate_hz 100; expected"),
        (schema.Simulation, {"step_s": 0.02}, r"less than or equal to 0.01"),
        (schema.FrequencySweep, {"kind": "frequency_sweep", "start_hz": 2, "end_hz": 1,
                                 "crest_pu": 0.01, "sweep_duration_s": 10},
         r"end_hz: 1 Hz is not above start_hz \(2 Hz\); expected start_hz < end_hz"),
        (schema.OperatingPoint, {"gross_head_m": 60},
         r"got neither power_mw nor stroke_pct; expected power_mw \[MW\] and/or stroke_pct \[%\]"),
        (schema.Expectation, {}, r"got neither metric nor text"),
        (schema.Expectation, {"text": "x", "max": 1}, r"metric: missing; expected, tolerance, min "
                                                      r"and max need a metric"),
        (schema.Expectation, {"metric": "stable"}, r"metric 'stable' has nothing to check"),
        (schema.Expectation, {"metric": "stable", "expected": 1},
         r"tolerance: missing; expected a tolerance with 'expected'"),
        (schema.Expectation, {"metric": "stable", "min": 2, "max": 1},
         r"min: 2 is above max \(1\); expected min <= max"),
        (schema.Expectation, {"metric": "stable", "signal": "speed", "min": 1},
         r"signal: unknown signal 'speed'; expected one of freq_dev, "),
        (schema.Recording, {"file": "a.csv", "channels": {"speed": {"name": "n"}}},
         r"speed: unknown signal 'speed'; expected one of freq_dev, "),
        (schema.Channel, {"name": "n", "unit": "kW"}, r"Input should be 'pu', 'MW'"),
        (schema.Conduit, {"length_m": 10, "area_m2": 2, "diameter_m": 1}, r"Extra inputs are not permitted"),
        (schema.Conduit, {"length_m": float("inf"), "area_m2": 2}, r"finite number"),
        (schema.Conduit, {"length_m": True, "area_m2": 2}, r"Input should be a valid number"),
        (schema.Channel, {"name": "P", "scale": 0}, r"scale: 0 makes the channel a constant; "
                                                    r"expected a multiplier other than 0"),
        (schema.Channel, {"name": " "}, r"got an empty text \(' '\); expected a name"),
        (schema.FrequencyRamp, {"kind": "frequency_ramp", "rate_pu_per_s": 0.01,
                                "ramp_duration_s": 100},
         r"ramp_duration_s: 100 s at 0.01 pu/s ends at a frequency deviation of 1 pu; expected "
         r"at most 0.2 pu either way"),
        (schema.GateRamp, {"kind": "gate_ramp", "rate_pu_per_s": -1, "ramp_duration_s": 3},
         r"moves the gate set point by -3 pu; expected at most 2 pu"),
        (schema.PolynomialCharacteristics, {"flow_vs_stroke": [0, 0.1], "power_vs_flow": [1, 0]},
         r"flow_vs_stroke: gives 0.1 pu at full stroke \(G = 1\); expected about 1 pu"),
        (schema.PolynomialCharacteristics, {"flow_vs_stroke": [1, 0], "power_vs_flow": [-1, 0]},
         r"power_vs_flow: gives -1 pu at rated flow \(Q = 1\); expected about 1 pu"),
        (schema.TableCharacteristics, {"stroke_pct": [0, 50, 100], "flow_m3s": [1, 2, 3],
                                       "power_mw": [-3, -2, -1]},
         r"power_mw: the last row gives -1 MW; expected a positive power at the largest stroke"),
        (schema.SignalFile, {"kind": "file", "target": "gate", "path": "C:\\data\\x.csv",
                             "value_column": "v"}, r"got the absolute path"),
        (schema.SignalFile, {"kind": "file", "target": "gate", "path": "a/../../x.csv",
                             "value_column": "v"}, r"which leaves the plan's folder"),
        (schema.Expectation, {"text": "x", "signal": "gate"},
         r"metric: missing; a signal or a frequency_hz needs a metric computed on it"),
        (schema.Expectation, {"text": "x" * 2001}, r"String should have at most 2000 characters"),
        (schema.Expectation, {"text": "two\nlines\tand a tab"}, None),
        (schema.Expectation, {"metric": "resonance_hz", "signal": "gate", "min": 0},
         r"signal: resonance_hz is not computed on gate; expected one of TU_pelec"),
        (schema.CampaignInfo, {"title": "t", "plant": "p", "unit": "u", "engineer": "e",
                               "start_date": __import__("datetime").date(9999, 1, 1)},
         r"less than or equal to 2199-12-31"),
    ],
    ids=lambda v: v.__name__ if isinstance(v, type) else None,
)
def test_section_checks(model, data, message):
    if message is None:  # accepted
        model.model_validate(data)
        return
    with pytest.raises(ValidationError, match=message):
        model.model_validate(data)


def test_optional_sections_take_their_defaults():
    data = yaml.safe_load(example_text())
    for name in ("island", "grid", "pss", "bench", "simulation", "steady_state"):
        data.pop(name, None)
    data["tests"] = [t for t in data["tests"] if not t.get("pss")]
    plan = schema.Plan.model_validate(data)
    assert plan.pss is None
    assert plan.simulation.step_s == 0.001 and plan.simulation.sample_rate_hz == 100.0
    assert plan.island.freq_dev_min_pu == -0.05
    assert plan.extensions.elastic_water_column is None


def test_models_are_frozen(example):
    with pytest.raises(ValidationError, match="frozen"):
        example.unit.rated_mva = 50


def test_test_by_number(example):
    assert example.test(4).title == "Load step +5 %, gate feedback"
    with pytest.raises(KeyError, match=r"no test #99 in the plan"):
        example.test(99)


def test_test_day_within_the_campaign():
    bad = replace("    day: 1\n", "    day: 4\n")(example_text())
    with pytest.raises(PlanError, match=r"tests\[0\]\.day: test #1 is on day 4 but campaign\.days "
                       r"is 3; expected a day from 1 to 3"):
        parse_plan(bad, source="p.yaml")


def test_elastic_segments_coarse_enough_load():
    text = replace(
        "steady_state:\n",
        "extensions:\n  elastic_water_column: {wave_travel_time_s: 0.05, segments: 10}\n\nsteady_state:\n",
    )(example_text())
    ewc = parse_plan(text).extensions.elastic_water_column
    assert ewc.segments == 10  # 5 ms per segment: exactly 5 steps of 1 ms


def test_signals_are_the_bench_names():
    assert schema.SIGNALS == ("freq_dev", "pid_out", "gate", "TU_pelec", "TU_pmec", "Sim_pmec",
                              "Sim_pelec", "head", "flow", "pss_dv", "pmec")


def _plan_with(old: str, new: str):
    return parse_plan(replace(old, new)(example_text()), source="p.yaml")


def test_unit_cross_checks():
    with pytest.raises(ValidationError, match=r"conduits: give Tw = 2\.888e\+06 s by Equation 1 "
                       r".*expected a water starting time from 0\.01 to 20 s"):
        schema.Unit.model_validate(unit_data(conduits=[{"length_m": 100_000, "area_m2": 0.01}]))
    with pytest.raises(ValidationError, match=r"rated_turbine_power_mw: 95 MW for a generator of "
                       r"1000 MVA; expected 0\.2 to 2 times rated_mva"):
        schema.Unit.model_validate(unit_data(rated_mva=1000))


def test_plan_cross_checks():
    with pytest.raises(PlanError, match=r"extensions\.tailwater_rise\.rise_m_per_m3s: 0\.5 m per "
                       r"m3/s raises the tailwater by 85 m at rated flow; expected at most half"):
        _plan_with("steady_state:\n", "extensions:\n  tailwater_rise: {rise_m_per_m3s: 0.5}\n"
                   "\nsteady_state:\n")
    with pytest.raises(PlanError, match=r"tests\[11\]\.anticipated\[0\]\.metric: droop_pu is "
                       r"computed on step, frequency-ramp, load-step and file tests only, and test "
                       r"#12 is a open_loop gate_ramp test"):
        _plan_with("        metric: water_hammer_depth\n        signal: TU_pelec\n"
                   "        expected: -0.0072\n        tolerance: 0.0015\n\n  - number: 13",
                   "        metric: droop_pu\n        max: 0.0\n\n  - number: 13")
    with pytest.raises(PlanError, match=r"tests\[0\]\.duration_s: test #1: 300 s at "
                       r"simulation\.step_s 1e-05 s is 3e\+07 steps; expected at most 20,000,000"):
        _plan_with("simulation:\n  step_s: 0.001\n", "simulation:\n  step_s: 0.00001\n")


def test_strict_types_keep_what_yaml_reads_as_numbers_and_dates():
    plan = _plan_with("  step_s: 0.001\n", "  step_s: 1e-3\n")  # YAML 1.1 reads 1e-3 as a text
    assert plan.simulation.step_s == 0.001
    assert plan.unit.rated_mva == 100 and isinstance(plan.unit.rated_mva, float)
    assert plan.tests[0].number == 1 and plan.campaign.start_date.isoformat() == "2027-03-08"
