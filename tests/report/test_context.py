"""The report's context, chapter by chapter, without a render: the settings tables, the
polynomials written out by the template, and the model's curves of the closed loop tests
(the validation's replays where the run has them, simulations otherwise)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from numpy.testing import assert_array_equal

import campaign.simulator
from campaign.plan import load_plan
from campaign.report.chapters.figure_list import FigureList
from campaign.report.chapters.governor import settings_rows
from campaign.report.chapters.model_curves import ModelCurves
from campaign.report.chapters.test_figures import figures_of_test
from campaign.report.chapters.turbine import equations
from campaign.report.render import environment, search_path
from campaign.run_folder import write_columns_csv

from .conftest import EXAMPLE


@pytest.fixture(scope="module")
def plan():
    return load_plan(EXAMPLE)


# ----------------------------------------------------------------- settings tables


def test_settings_rows_add_the_extensions_only_when_they_are_on(plan):
    rows = settings_rows(plan)
    assert list(rows) == ["governor", "servo"]
    assert rows["governor"][0] == ("Proportional gain Kp", "2", "pu stroke / pu frequency")
    assert len(rows["governor"]) == 10
    assert [label for label, _, _ in rows["servo"]] == [
        "Position loop gain Kv", "Distributing valve time constant Tv", "Valve characteristic",
        "Maximum opening speed", "Maximum closing speed", "Position limits"]
    on = plan.model_copy(update={"extensions": plan.extensions.model_copy(
        update={"servo_dead_time_s": 0.15, "backlash_pu": 0.004})})
    servo = settings_rows(on)["servo"]
    assert servo[:6] == rows["servo"]
    assert servo[6:] == [("Dead time", "0.15", "s"), ("Linkage backlash", "0.004", "pu")]
    on_frequency = plan.model_copy(update={"governor": plan.governor.model_copy(
        update={"derivative_on": "frequency"})})
    governor = settings_rows(on_frequency)["governor"]
    assert governor[4] == ("Derivative acts on", "the frequency deviation only", "")
    assert governor[:4] + governor[5:] == rows["governor"]


def test_checklist_states_the_variants(plan):
    from campaign.report.preparation import checklist

    def values(p):
        return {i.item: i.value for i in checklist(p)}

    grid, model = ("Grid reactance and damping (power oscillation)",
                   "Model recognized from the manufacturer's documentation")
    base = values(plan)
    assert base[grid] == "X = 0.25 pu, D = 10 pu"
    assert base[model] == "PID, gate feedback, R = 5 %"
    changed = plan.model_copy(update={
        "grid": plan.grid.model_copy(update={"uncertain": True}),
        "governor": plan.governor.model_copy(update={"derivative_on": "frequency"})})
    assert values(changed)[grid] == "X = 0.25 pu, D = 10 pu, uncertain (calibrated)"
    assert values(changed)[model] == "PID, gate feedback, R = 5 %, derivative on the frequency"
    mech = plan.model_copy(update={"grid": plan.grid.model_copy(update={"tu_pelec": "mechanical"})})
    assert values(mech)[grid] == "TU_pelec is the mechanical power (no swing)"


def test_steady_state_points_follow_the_head_exponent(plan):
    # the preparation's expected powers are the model's: p = h^alpha P_Q(q)
    from campaign.report.preparation import steady_state_points

    alpha = plan.model_copy(update={"unit": plan.unit.model_copy(
        update={"power_head_exponent": 2.0})})
    base, other = steady_state_points(plan), steady_state_points(alpha)
    n = len(plan.steady_state.strokes_pct)  # the rows at the plan's strokes come first
    assert n > 0
    for b, o in zip(base[:n], other[:n], strict=True):
        h = b["net_head_m"] / plan.unit.rated_net_head_m
        assert o["net_head_m"] == b["net_head_m"]
        assert abs(o["power_mw"] - b["power_mw"] * h) <= 1e-9 * abs(b["power_mw"])


# ----------------------------------------------------------------- equations


@pytest.fixture(scope="module")
def macros():
    return environment(search_path(None)).get_template("macros.html.j2").make_module()


@pytest.mark.parametrize("coefs, var, html", [
    ([0.0069, -0.5890, 1.8507, -0.2686], "G",
     "0.0069 G<sup>3</sup> − 0.5890 G<sup>2</sup> + 1.8507 G − 0.2686"),
    ([-1.0311, 1.5282], "Q", "−1.0311 Q + 1.5282"),
    ([2, 0.0, -0.00004], "G", "2.0000 G<sup>2</sup> + 0.0000 G − 0.0000"),
    ([0.5], "G", "0.5000"),
])
def test_the_polynomial_macro_writes_the_coefficients(macros, coefs, var, html):
    assert str(macros.polynomial(coefs, var)) == html


def test_the_equations_are_coefficients_not_html(plan):
    eq = equations(plan)
    p = plan.unit.characteristics.polynomial
    assert eq == {"kind": "polynomial", "flow_vs_stroke": p.flow_vs_stroke,
                  "power_vs_flow": p.power_vs_flow, "power_vs_stroke": p.power_vs_stroke}
    assert all(type(c) is float for c in eq["flow_vs_stroke"])


# ----------------------------------------------------------------- the model's curves


def fake_run(plan, folder, validated=(), source="bench"):
    validation = {"tests": list(validated)} if validated else None
    return SimpleNamespace(plan=plan, source=source, validation=validation,
                           path=lambda name, what: folder / name)


def write_overlay(folder, number, columns):
    (folder / "validation").mkdir(exist_ok=True)
    t = np.arange(0.0, 2.0, 0.5)
    data = {"time_s": t, **{name: t * k + 1.0 for k, name in enumerate(columns, start=1)}}
    write_columns_csv(folder / "validation" / f"{number}.csv", data)  # as validate writes it
    return t, data


def no_simulation(*args, **kwargs):
    raise AssertionError("simulated although the validation replayed the test")


def test_a_validated_test_takes_the_validations_replays(plan, tmp_path, monkeypatch):
    monkeypatch.setattr(campaign.simulator, "simulate", no_simulation)
    t, data = write_overlay(tmp_path, 4, [
        "freq_dev_measured_pu", "freq_dev_plan_pu", "freq_dev_extended_pu",
        "freq_dev_classical_pu", "Sim_pelec_plan_pu", "Sim_pelec_classical_pu"])
    curves = ModelCurves(fake_run(plan, tmp_path, validated=[4]))
    sims = curves.closed_loop(plan.test(4))
    assert set(sims) == {"model", "classical"}
    assert set(sims["model"].signals) == {"freq_dev", "Sim_pelec"}
    assert_array_equal(sims["model"].time_s, t)
    assert_array_equal(sims["model"].signals["freq_dev"], data["freq_dev_plan_pu"])
    assert_array_equal(sims["classical"].signals["Sim_pelec"], data["Sim_pelec_classical_pu"])
    assert curves.closed_loop(plan.test(4)) is sims  # read once


def test_a_test_the_validation_left_out_is_simulated(plan, tmp_path, monkeypatch):
    seen = []

    def simulate(plan_, test, turbine_model=None):
        seen.append((test.number, turbine_model))
        return SimpleNamespace(time_s=np.zeros(2), signals={"freq_dev": np.ones(2)})

    monkeypatch.setattr(campaign.simulator, "simulate", simulate)
    write_overlay(tmp_path, 4, ["freq_dev_plan_pu"])
    bench = ModelCurves(fake_run(plan, tmp_path, validated=[4]))
    assert set(bench.closed_loop(plan.test(6))) == {"model", "classical"}
    assert seen == [(6, None), (6, "ieee")]
    # a validated test whose overlay file is missing is simulated too
    (tmp_path / "validation" / "4.csv").unlink()
    assert set(ModelCurves(fake_run(plan, tmp_path, validated=[4])).closed_loop(
        plan.test(4))) == {"model", "classical"}
    # a simulation run is compared with the classical model only
    seen.clear()
    assert set(ModelCurves(fake_run(plan, tmp_path, source="sim")).closed_loop(
        plan.test(6))) == {"classical"}
    assert seen == [(6, "ieee")]


def overlay_labels(plan, folder, columns, monkeypatch):
    """The legends of Test #4's 'mechanical power and load' figure with an overlay."""
    monkeypatch.setattr(campaign.simulator, "simulate", no_simulation)
    write_overlay(folder, 4, columns)
    run = fake_run(plan, folder, validated=[4])
    t = np.linspace(0.0, 2.0, 5)
    trace = SimpleNamespace(time_s=t, signals={"Sim_pmec": t, "Sim_pelec": t}, fs_hz=2.0)
    figures = FigureList()
    jobs = figures_of_test(figures, run, plan.test(4), {"figures": {}}, trace, {4},
                        ModelCurves(run))
    job = next(j for j in jobs if j.id == "fig-t4-overlay-power")
    return [c.label for o in job.make.args[0] for c in (o.measured, *o.models)]


def test_the_closed_loop_figures_draw_what_the_validation_replayed(plan, tmp_path,
                                                                    monkeypatch):
    labels = overlay_labels(plan, tmp_path, ["Sim_pelec_plan_pu", "Sim_pelec_classical_pu"],
                            monkeypatch)
    # the validation's overlays hold no Sim_pmec: no model curve of it, rather than one of
    # another simulation; the load is the test's (the disturbance, the same in the models)
    assert labels == ["Test, mechanical power, raw", "Test, load"]
    labels = overlay_labels(plan, tmp_path, ["Sim_pmec_plan_pu", "Sim_pmec_classical_pu",
                                             "Sim_pelec_plan_pu", "Sim_pelec_classical_pu"],
                            monkeypatch)
    assert labels == ["Test, mechanical power, raw", "Plan's model, mechanical power",
                      "Classical model, mechanical power", "Test, load"]


def test_every_extension_switched_on_adds_its_settings_rows(plan):
    from campaign.model.extensions import REGISTRY

    off = settings_rows(plan)
    for e in REGISTRY:
        on = plan.model_copy(update={"extensions": plan.extensions.model_copy(
            update={e.key: e.on})})
        rows = settings_rows(on)
        added = [r for table in rows.values() for r in table
                 if r not in [x for t in off.values() for x in t]]
        assert added == e.settings(e.on, plan), e.key
        assert all(len(r) == 3 and r[1] for r in added), e.key


def test_the_extensions_switched_on_add_their_blocks_to_their_points_diagram(plan):
    from campaign.model.extensions import REGISTRY
    from campaign.model.extensions.base import POINTS
    from campaign.report.chapters.governor import diagram_blocks

    for point in POINTS:
        assert diagram_blocks(plan, point) == []
    for e in REGISTRY:
        if e.diagram is None:
            continue
        on = plan.model_copy(update={"extensions": plan.extensions.model_copy(
            update={e.key: e.on})})
        assert diagram_blocks(on, e.point) == [e.diagram(e.on, plan)], e.key


# ----------------------------------------------------------------- the validation chapter


def test_the_validation_chapter_gives_the_causes_correlations_and_marks_screened_trials(plan):
    from campaign.report.chapters.validation import validation_chapter
    from campaign.results_io import from_json
    from campaign.validation.records import Validation

    pair = "water_starting_time.water_starting_time_s ~ servo_dead_time.dead_time_s"
    v = from_json(Validation, {
        "tests": [1], "verdict": "extended",
        "causes": [{"name": "servo_dead_time", "parameters": {"dead_time_s": 0.25}},
                   {"name": "water_starting_time",
                    "parameters": {"water_starting_time_s": 1.9}}],
        "ranking": [
            {"name": "servo_dead_time", "round": 1, "delta_bic": -900.0,
             "residual_share_removed": 0.9, "cross_validation": "2/2", "kept": True,
             "parameters": {"dead_time_s": 0.25}},
            {"name": "backlash", "round": 1, "delta_bic": None, "residual_share_removed": 0.0,
             "cross_validation": "0/0", "kept": False, "parameters": {"backlash_pu": 0.0007},
             "reasons": ["no point of its range removes 5 % of the misfit"]},
            {"name": "water_starting_time", "round": 2, "delta_bic": -60.0,
             "residual_share_removed": 0.5, "cross_validation": "2/2", "kept": True,
             "parameters": {"water_starting_time_s": 1.9}, "correlation": {pair: -0.4213}},
        ]})
    run = SimpleNamespace(plan=plan)
    chapter = validation_chapter(run, FigureList(), SimpleNamespace(validation=v,
                                                                   overlay=lambda n: None))
    assert chapter["correlations"] == [(pair, "-0.42")]
    rows = {r[1]: r for r in chapter["ranking"]}
    assert rows["servo_dead_time"][4] == "2/2" and rows["servo_dead_time"][6] == \
        "dead_time_s = 0.25"
    # stopped by the screening: no ΔBIC, no cross-validation, its grid's best point said so
    assert rows["backlash"][2] == "–" and rows["backlash"][4] == "–"
    assert rows["backlash"][6] == "not fitted; the grid's best point: backlash_pu = 0.0007"
