"""The diagnosis finds an effect hidden in bench recordings.

Each hypothesis of the library gets a case. The example plan's Tests #1-#4 (shortened), plus
the tests that identify the effect, are recorded by the bench with the effect switched on in
the plan that plays the unit. The size is realistic, the recordings have noise, offsets and
the bench's channel names and units, and they are written to CSV and COMTRADE files. The whole
pipeline then runs from those files: ``run_plan(source='bench')``, then ``validate_run``.

A case asserts:

* the verdict is ``extended`` and the hidden cause is the only one named;
* its parameters are recovered within the tolerance stated in the case;
* the gain is real. The *affected* signals are those where the plan's model misses by more
  than ``VISIBLE`` times what it misses in the control campaign (no effect, and the same noise:
  Test #N's noise has the same seed in every case). On each of them the extended model's
  NRMSE is at most ``1 - GAIN_MARGIN`` of the plan model's; no signal gets worse (beyond
  ``WORSE_MARGIN``); and the extended model's cost is within ``NOISE_MARGIN`` of the noise
  floor;
* the plan written with ``write_plan`` loads, has the fitted extension on, and the diagnosis
  with it finds the model adequate.

Also tested: the control case (``adequate``, no cause), two effects at once (both named), an
effect outside the library (``unexplained``, no cause), the keys of ``validation.json``,
re-validation with the written plan, and the CLI.
"""

from __future__ import annotations

import json
import math
import re
import shutil
from dataclasses import dataclass, field

import pytest
from typer.testing import CliRunner

from campaign.cli import app
from campaign.plan import load_plan
from campaign.runner import run_plan
from campaign.validation.diagnose import diagnose
from campaign.validation.hypotheses import BY_NAME, LIBRARY, apply_all
from campaign.validation.validate import read_run, validate_run

from .campaigns import ADDED_TESTS, BASE_TESTS, bench_plan_file

VISIBLE = 3.0
"""A signal shows the effect when the plan's model misses it by more than this many times what
it misses in the control campaign."""

GAIN_MARGIN = 0.5
"""On those signals the extended model removes at least this share of the plan model's NRMSE."""

NOISE_MARGIN = 1.25
"""The extended model's cost is at most this many times the noise floor."""

WORSE_MARGIN = 1.2
"""No signal's NRMSE grows with the extension beyond this many times the larger of the plan
model's and the control campaign's."""

ALL_TESTS = BASE_TESTS + tuple(t["number"] for t in ADDED_TESTS)

UNIT_SUFFIX = re.compile(r"_(s|m|pu|pu_per_s|m_per_m3s|gain|share|exponent)$")
"""The unit in a parameter's name; ``_gain`` is a ratio to the plan's value, ``_share`` a
fraction in [0, 1] and ``_exponent`` a power (both dimensionless)."""


@dataclass(frozen=True)
class Hidden:
    """One hidden effect: its values in the unit, the tests added to #1-#4 and the tolerance.

    ``tolerance`` maps a parameter to ``("abs", amount)`` or ``("rel", fraction)``;
    ``extra["sections"]`` changes plan sections in the plan and the unit alike (a unit tuned
    otherwise than the example).
    """

    name: str
    values: dict
    added: tuple
    tolerance: dict
    why: str
    xfail: str | None = None
    extra: dict = field(default_factory=dict)

    @property
    def tests(self) -> tuple:
        return BASE_TESTS + self.added


CASES = (
    Hidden("servo_dead_time", {"dead_time_s": 0.25}, (),
           {"dead_time_s": ("abs", 0.05)},
           "the issue's figure"),
    Hidden("opening_rate_limit", {"opening_rate_pu_per_s": 0.03}, (23,),
           {"opening_rate_pu_per_s": ("rel", 0.15)},
           "the issue's figure for the rates; the -0.01 pu step asks for more than the plan's "
           "0.10 pu/s"),
    Hidden("closing_rate_limit", {"closing_rate_pu_per_s": 0.04}, (24,),
           {"closing_rate_pu_per_s": ("rel", 0.15)},
           "as the opening rate; the +0.01 pu step asks for more than the plan's 0.125 pu/s"),
    Hidden("backlash", {"backlash_pu": 0.004}, (),
           {"backlash_pu": ("rel", 0.20)},
           "0.0008 pu is 4 times the gate's noise; the sinus's reversals identify the width "
           "to about that"),
    Hidden("frequency_dead_band", {"dead_band_pu": 0.0005}, (21, 22),
           {"dead_band_pu": ("rel", 0.10)},
           "half of the +/-0.001 pu steps disappears into the band; 10 % is 5e-5 pu, 5 % of "
           "those steps"),
    Hidden("water_starting_time", {"water_starting_time_s": 1.9}, (25,),
           {"water_starting_time_s": ("rel", 0.10)},
           "the issue's figure (the plan's 1.50 s from its conduits)"),
    Hidden("elastic_water_column", {"wave_travel_time_s": 0.3}, (),
           {"wave_travel_time_s": ("rel", 0.10)},
           "the sweep up to 3 Hz crosses the 1/(4 Te) = 0.83 Hz resonance; 10 % moves it by "
           "0.08 Hz"),
    Hidden("surge_tank", {"tunnel_water_starting_time_s": 8.0, "tank_filling_time_s": 100.0,
                          "tunnel_loss_share": 0.5},
           (26,),
           {"tunnel_water_starting_time_s": ("rel", 0.15), "tank_filling_time_s": ("rel", 0.15),
            "tunnel_loss_share": ("abs", 0.25)},
           "the 300 s step shows 1.7 periods of 2 pi sqrt(Tw F) = 178 s; its amplitude and "
           "period fix both to about 15 %, and the period to 5 %; the oscillation's decay the "
           "tunnel's share of the head loss",
           extra={"period_rel": 0.05}),
    Hidden("head_loss", {"head_loss_at_rated_flow_m": 4.0}, (27,),
           {"head_loss_at_rated_flow_m": ("rel", 0.10)},
           "twice the plan's 2 m: the slow ramp's 0.4 pu of flow lowers the net head by 0.8 m "
           "more than the model's (1.3 % of the head), twenty times its transducer's noise"),
    Hidden("tailwater_rise", {"rise_m_per_m3s": 0.01, "lag_s": 20.0}, (26,),
           {"rise_m_per_m3s": ("rel", 0.25), "lag_s": ("rel", 0.5)},
           "0.17 m on 58 m for the 0.1 pu flow change of the steps: a 0.4 % change of power "
           "(4 times the noise) that the lag makes slow; the lag only shapes how the power "
           "settles, and is known less well"),
    Hidden("power_transducer_lag", {"lag_s": 0.3}, (),
           {"lag_s": ("rel", 0.10)},
           "the sweep's phase of power above 0.5 Hz gives the lag to a few hundredths of a "
           "second"),
    Hidden("turbine_characteristic", {"power_gain": 0.95, "head_exponent": 1.0},
           (), {"power_gain": ("abs", 0.01), "head_exponent": ("abs", 0.1)},
           "the issue's figure (power gain 0.95); the steady changes of Tests #1 and #4 and "
           "the strokes before the steps fix the power to 1 %; every "
           "test is at 61 m, and the water hammer's head change (alpha h^(alpha - 1) P_Q dh) "
           "gives the head exponent (fitted 0.995 +/- 0.025)"),
    Hidden("frequency_measurement_delay", {"delay_s": 0.15}, (),
           {"delay_s": ("abs", 0.03)},
           "a digital governor's measurement over a few periods; the PID output's start after "
           "the injected steps gives it"),
    Hidden("pid_structure", {"derivative_on_frequency_share": 1.0}, (26,),
           {"derivative_on_frequency_share": ("abs", 0.15)},
           "the derivative's kick on the droop feedback (the power's in Test #1, the gate's in "
           "Test #26), R Kd dG/dt; with the example's Kd = 0.3 s it is 4 % of the PID output's "
           "jump for 0.2 s, within the bench's noise (the cost 1.08 x its floor): the unit "
           "and the plan have Kd = 1.5 s here",
           extra={"sections": {"governor": {"kd_s": 1.5, "derivative_filter_s": 0.6}}}),
    Hidden("grid_connection", {"grid_reactance_pu": 0.4, "grid_damping_pu": 20.0}, (),
           {"grid_reactance_pu": ("rel", 0.10), "grid_damping_pu": ("rel", 0.30)},
           "the sweep of Test #2 crosses the electromechanical resonance (1.33 Hz with the "
           "plan's 0.25 pu, 1.23 Hz with 0.4 pu): its frequency gives the reactance, its "
           "height the damping, less well",
           xfail="found (0.399 pu, 99.5 % of the misfit removed) but not named: with the "
                 "conventions integrated out (the recorded power's filter, the valve's "
                 "saturation move it most) its uncertainty is 0.07 pu, 2.1 from the plan's "
                 "0.25 (needs 3)"),
)


def _within(value: float, hidden: float, tolerance) -> bool:
    kind, amount = tolerance
    return abs(value - hidden) <= (amount * abs(hidden) if kind == "rel" else amount)


def ranking_table(validation: dict) -> str:
    """The diagnosis's ranking, one hypothesis a line (for the failure messages)."""
    rows = [f"verdict {validation['verdict']}, causes "
            f"{[(c['name'], c['parameters']) for c in validation['causes']]}, cost "
            f"{validation['cost']}"]
    for r in validation["ranking"]:
        params = ", ".join(f"{k}={v:.4g}" for k, v in r["parameters"].items())
        dbic = r["delta_bic"] if r["delta_bic"] is not None else float("nan")
        rows.append(f"{r['round']} {r['name']:24s} dBIC {dbic:10.1f} removed "
                    f"{r['residual_share_removed']:6.3f} cv {r['cross_validation']:>4s} "
                    f"{'kept' if r['kept'] else '    '} {params}"
                    + (f" ({'; '.join(r['reasons'])[:200]})" if r.get("reasons") else ""))
    return "\n".join(rows)


# ----------------------------------------------------------------- the campaigns


@pytest.fixture(scope="session")
def control(campaign_of):
    """No effect: every test recorded, the unit is the plan."""
    return campaign_of("control", {}, ALL_TESTS)


def hidden_campaign(campaign_of, case: Hidden):
    return campaign_of(case.name, {case.name: case.values}, case.tests,
                       sections=case.extra.get("sections"))


def dead_time_case():
    return next(c for c in CASES if c.name == "servo_dead_time")


def assert_gain_is_real(validation: dict, control_validation: dict) -> list:
    """The gain on the signals the effect shows in (see the module); returns them."""
    nrmse, gain = validation["change_nrmse"], validation["gain"]
    reference = control_validation["change_nrmse"]
    affected = []
    for n, signals in nrmse.items():
        for sig, e in signals.items():
            assert gain[n][sig] == pytest.approx(e["baseline"] - e["extended"], abs=1e-12)
            if e["baseline"] > VISIBLE * reference[n][sig]["baseline"]:
                affected.append((n, sig, e["baseline"], e["extended"]))
    assert affected, f"the effect shows in no signal:\n{nrmse}"
    for n, signals in nrmse.items():
        for sig, e in signals.items():
            worst = WORSE_MARGIN * max(e["baseline"], reference[n][sig]["baseline"])
            assert e["extended"] <= worst, (
                f"Test #{n} {sig}: NRMSE {e['baseline']:.4f} -> {e['extended']:.4f}, worse with "
                "the extension")
    for n, sig, base, ext in affected:
        assert ext <= (1.0 - GAIN_MARGIN) * base, (
            f"Test #{n} {sig}: NRMSE {base:.4f} -> {ext:.4f}, less than {GAIN_MARGIN:.0%} removed")
    cost = validation["cost"]
    assert cost["baseline"] > NOISE_MARGIN * cost["noise"]
    assert cost["extended"] <= NOISE_MARGIN * cost["noise"], ranking_table(validation)
    return affected


def assert_extended_plan_is_adequate(campaign) -> None:
    """The written plan loads with the fitted extensions on; the diagnosis finds it adequate."""
    extended = load_plan(campaign.extended_plan)
    original = load_plan(campaign.run_dir / "plan.yaml")
    fitted = {c["name"]: c["parameters"] for c in campaign.validation["causes"]}
    assert extended.model_dump() == apply_all(original, fitted).model_dump()
    assert extended.model_dump() != original.model_dump()
    _, _, traces = read_run(campaign.run_dir)
    again = diagnose(extended, traces, campaign.tests, workers=2)
    assert again.verdict == "adequate", [(t.name, t.kept, t.values) for t in again.trials]
    assert again.causes == {}


# ----------------------------------------------------------------- the control case


def test_control_without_effect_is_adequate(control):
    v = control.validation
    assert v["verdict"] == "adequate", ranking_table(v)
    assert v["causes"] == []
    # the search runs whatever the baseline's verdict: every hypothesis tried, none kept
    assert sorted(r["name"] for r in v["ranking"] if r["round"] == 1) == sorted(BY_NAME)
    assert not any(r["kept"] for r in v["ranking"])
    assert all(r["reasons"] for r in v["ranking"])
    assert all(j["baseline"]["within"] for sigs in v["judgement"].values()
               for j in sigs.values())
    assert v["cost"]["baseline"] <= NOISE_MARGIN * v["cost"]["noise"]
    for signals in v["change_nrmse"].values():
        for e in signals.values():
            assert e["extended"] == e["baseline"]
    assert sorted(int(n) for n in v["change_nrmse"]) == list(ALL_TESTS)


def test_the_pipeline_runs_from_the_bench_files(control):
    """The recordings are files in the formats and channels the plan declares; the run
    imported them."""
    plan = load_plan(control.plan_path)
    manifest = json.loads((control.run_dir / "manifest.json").read_text())
    assert manifest["source"] == "bench"
    imported = {e["file"] for e in manifest["inputs"][1:]}
    for n in ALL_TESTS:
        rec = plan.test(n).recording
        path = control.folder / rec.file
        assert path.is_file()
        assert str(path) in imported
        if path.suffix == ".csv":
            names, units = path.read_text().splitlines()[:2]
            assert names.split(";") == ["Time"] + [c.name for c in rec.channels.values()]
            assert "MW" in units.split(";") and "mm" in units.split(";")
    assert plan.test(4).recording.file.endswith(".cfg")
    assert (control.folder / "bench" / "test4.dat").is_file()


# ----------------------------------------------------------------- one case per hypothesis


def test_every_hypothesis_has_a_case():
    assert [c.name for c in CASES] == [h.name for h in LIBRARY]
    for c in CASES:
        assert set(c.values) == {p.name for p in BY_NAME[c.name].parameters} == set(c.tolerance)


@pytest.mark.parametrize("case", [
    pytest.param(c, id=c.name, marks=[pytest.mark.xfail(strict=True, reason=c.xfail)]
                 if c.xfail else []) for c in CASES])
def test_hidden_effect_is_named_and_recovered(case, campaign_of, control):
    campaign = hidden_campaign(campaign_of, case)
    v = campaign.validation
    table = ranking_table(v)
    assert v["verdict"] == "extended", table
    assert [c["name"] for c in v["causes"]] == [case.name], table
    fitted = v["causes"][0]["parameters"]
    for name, hidden in case.values.items():
        assert UNIT_SUFFIX.search(name), name
        assert _within(fitted[name], hidden, case.tolerance[name]), (
            f"{name}: fitted {fitted[name]:.4g}, hidden {hidden:.4g}, tolerance "
            f"{case.tolerance[name]} ({case.why})\n{table}")
    if "period_rel" in case.extra:
        def period(p):
            return 2 * math.pi * math.sqrt(p["tunnel_water_starting_time_s"]
                                           * p["tank_filling_time_s"])
        assert period(fitted) == pytest.approx(period(case.values), rel=case.extra["period_rel"])
    assert_gain_is_real(v, control.validation)
    assert_extended_plan_is_adequate(campaign)


def test_uncertainty_covers_the_hidden_value(campaign_of):
    """Each fitted parameter is within 3 of its reported standard uncertainties of the hidden
    value (the cases the diagnosis gets right), and the uncertainty says the parameter is
    identified: below three quarters of its value, for the parameters the library does not
    mark as known loosely (``consistent=False``: the tailwater's lag, 20 s, whose level's time
    constant is weakly seen beside its rise in a 5-minute test, has an honest uncertainty of
    35 s once the conventions' spread is in it)."""
    misses = []
    for case in CASES:
        if case.xfail:
            continue
        cause = hidden_campaign(campaign_of, case).validation["causes"][0]
        loose = {p.name for p in BY_NAME[case.name].parameters if not p.consistent}
        for name, hidden in case.values.items():
            fitted, sigma = cause["parameters"][name], cause["uncertainty"][name]
            if not abs(fitted - hidden) <= 3 * sigma:
                misses.append(f"{case.name}.{name}: {fitted:.5g} +/- {sigma:.2g}, hidden {hidden:g}")
            if name not in loose and not sigma < 0.75 * abs(hidden):
                misses.append(f"{case.name}.{name}: uncertainty {sigma:.2g} too large for {hidden:g}")
    assert not misses, "\n".join(misses)


# ----------------------------------------------------------------- two effects, and none known

@dataclass(frozen=True)
class TwoEffects:
    """Two effects hidden at once, with the tolerance of each parameter (as in their cases)."""

    label: str
    effects: dict
    tests: tuple
    tolerance: dict
    parameters_xfail: str | None = None
    gain_xfail: str | None = None


TWO_EFFECTS = (
    TwoEffects(
        "dead time + transducer lag",
        {"servo_dead_time": {"dead_time_s": 0.25}, "power_transducer_lag": {"lag_s": 0.3}},
        BASE_TESTS, {"dead_time_s": ("abs", 0.05), "lag_s": ("rel", 0.10)},
    ),
    TwoEffects(
        "dead time + water starting time",
        {"servo_dead_time": {"dead_time_s": 0.25},
         "water_starting_time": {"water_starting_time_s": 1.9}},
        BASE_TESTS + (25,), {"dead_time_s": ("abs", 0.05), "water_starting_time_s": ("rel", 0.10)},
    ),
)


def _two(mark_reason_of):
    return [pytest.param(t, id=t.label, marks=[pytest.mark.xfail(strict=True, reason=r)]
                         if (r := mark_reason_of(t)) else []) for t in TWO_EFFECTS]


@pytest.mark.parametrize("two", _two(lambda t: None))
def test_two_effects_are_both_named(two, campaign_of):
    v = campaign_of(two.label, two.effects, two.tests).validation
    assert v["verdict"] == "extended", ranking_table(v)
    assert sorted(c["name"] for c in v["causes"]) == sorted(two.effects), ranking_table(v)


@pytest.mark.parametrize("two", _two(lambda t: t.parameters_xfail))
def test_two_effects_parameters_are_recovered(two, campaign_of):
    v = campaign_of(two.label, two.effects, two.tests).validation
    fitted = {c["name"]: c["parameters"] for c in v["causes"]}
    for name, values in two.effects.items():
        for p, hidden in values.items():
            assert _within(fitted[name][p], hidden, two.tolerance[p]), (
                f"{name}.{p}: fitted {fitted[name][p]:.4g}, hidden {hidden:.4g}\n"
                f"{ranking_table(v)}")


@pytest.mark.parametrize("two", _two(lambda t: t.gain_xfail))
def test_two_effects_gain_is_real(two, campaign_of, control):
    v = campaign_of(two.label, two.effects, two.tests).validation
    assert_gain_is_real(v, control.validation)


def _stiffer_pid(plan):
    """The unit's PID has kp 2.6 where the plan says 2.0: no hypothesis changes the gains."""
    return plan.model_copy(update={"governor": plan.governor.model_copy(update={"kp": 2.6})})


def test_effect_outside_the_library_is_unexplained(campaign_of):
    c = campaign_of("kp 2.6 (outside the library)", tests=BASE_TESTS, truth=_stiffer_pid)
    v = c.validation
    assert v["verdict"] == "unexplained", ranking_table(v)
    assert v["causes"] == []
    assert v["cost"]["baseline"] > 10 * v["cost"]["noise"]  # the difference is real
    assert {r["name"] for r in v["ranking"]} == {h.name for h in LIBRARY}
    assert not any(r["kept"] for r in v["ranking"])
    assert any("no hypothesis" in f for f in v["findings"])


# ----------------------------------------------------------------- validation.json, the plan


def test_validation_json_holds_the_results(campaign_of):
    c = hidden_campaign(campaign_of, dead_time_case())
    on_disk = json.loads((c.run_dir / "validation.json").read_text())
    returned = dict(c.validation)
    assert returned.pop("extended_plan") == str(c.extended_plan)
    assert on_disk == returned
    assert on_disk["verdict"] == "extended"
    (cause,) = on_disk["causes"]
    assert set(cause) >= {"name", "parameters", "uncertainty", "evidence"}
    assert cause["name"] == "servo_dead_time"
    assert list(cause["parameters"]) == ["dead_time_s"]
    assert set(cause["uncertainty"]) == {"dead_time_s"}
    assert 0 < cause["uncertainty"]["dead_time_s"] < 0.05
    assert "after the PID output" in cause["evidence"]
    assert sorted(on_disk["change_nrmse"]) == sorted(on_disk["gain"]) == [str(n) for n in BASE_TESTS]
    for n, signals in on_disk["change_nrmse"].items():
        assert {"pid_out", "gate", "TU_pelec"} <= set(signals)
        for sig, e in signals.items():
            assert set(e) == {"baseline", "extended"}
            assert on_disk["gain"][n][sig] == pytest.approx(e["baseline"] - e["extended"])
    assert "freq_dev" in on_disk["change_nrmse"]["4"]  # closed loop: the island's frequency too
    for n in BASE_TESTS:
        assert (c.run_dir / "validation" / f"{n}.csv").is_file()


def test_revalidating_with_the_written_plan_is_adequate(campaign_of, tmp_path):
    c = hidden_campaign(campaign_of, dead_time_case())
    written = load_plan(c.extended_plan)
    fitted = c.validation["causes"][0]["parameters"]["dead_time_s"]
    assert written.extensions.servo_dead_time_s == fitted
    copy = tmp_path / "run"
    shutil.copytree(c.run_dir, copy)
    shutil.copyfile(c.extended_plan, copy / "plan.yaml")
    again = validate_run(copy, workers=2)
    assert again["verdict"] == "adequate", ranking_table(again)
    assert again["causes"] == []
    assert again["cost"]["baseline"] == pytest.approx(c.validation["cost"]["extended"])


# ----------------------------------------------------------------- the command line


def test_cli_json_equals_validation_json(campaign_of, tmp_path):
    c = hidden_campaign(campaign_of, dead_time_case())
    copy = tmp_path / "run"
    shutil.copytree(c.run_dir, copy)
    result = CliRunner().invoke(app, ["validate", str(copy), "--tests", "1,4", "--json"])
    assert result.exit_code == 0, result.output
    on_disk = json.loads((copy / "validation.json").read_text())
    assert json.loads(result.stdout) == on_disk
    assert on_disk["tests"] == [1, 4]
    again = tmp_path / "again"
    shutil.copytree(c.run_dir, again)

    def same(d):  # but for when and where it was made
        return {k: v for k, v in d.items() if k not in ("created", "run")}

    assert same(on_disk) == same(validate_run(again, tests=[1, 4], workers=1))  # the library


def test_cli_refuses_a_sim_run(tmp_path):
    plan = bench_plan_file(tmp_path / "plan")
    run_plan(plan, tmp_path / "sim", source="sim", tests=[4])
    result = CliRunner().invoke(app, ["validate", str(tmp_path / "sim")])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = re.sub(r"\x1b\[[0-9;]*m", "", result.stderr).splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("error: ") and "a sim run" in lines[0] and "bench" in lines[0]


def test_the_validation_chapter_renders_in_the_report(campaign_of):
    """The report of a validated bench run has the validation chapter with its findings."""
    import shutil

    from pypdf import PdfReader

    from campaign.report import render_report

    campaign = campaign_of("report of a dead time", {"servo_dead_time": {"dead_time_s": 0.25}},
                           (1, 4))
    run = campaign.run_dir.parent / "report-copy"
    shutil.copytree(campaign.run_dir, run)
    out = render_report(run)
    text = "\n".join(page.extract_text() for page in PdfReader(out.pdf).pages)
    assert "Model validation" in text
    assert "servo_dead_time" in text and "dead_time_s" in text
    assert "Hypotheses tried" in text and "Tests and simulations" in text
    assert "measured and simulated on the plan's model" in text
    # the hypotheses table has a row for every hypothesis tried
    ranking = json.loads((run / "validation.json").read_text())["ranking"]
    table = text[text.index("Every hypothesis tried"):]
    flat = "".join(table.split())
    for trial in ranking:
        assert "".join(trial["name"].split()) in flat, trial["name"]
    assert len(ranking) >= 10
    # the drafted recommendations hand over the extended model with the cause found
    closing = " ".join(text[text.rindex("Recommendations (draft)"):].split())
    assert "Hand over the plan's model extended with servo_dead_time (dead_time_s = " in closing
    assert "Write your" not in text
