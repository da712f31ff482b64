"""The daily planning: the methodology's order rules (small to large, grouped by gross head,
the YAML's order irrelevant), the stroke check, a first page with the rules and the
warnings, one page per day with the governor settings to set and the columns to fill in."""

from __future__ import annotations

import random
import re
from types import SimpleNamespace

import pytest
from pypdf import PdfReader

from campaign.plan import load_plan
from campaign.report import render_planning
from campaign.report.planning import (
    RECORD_COLUMNS,
    SETTLING_MARGIN_MIN,
    estimate,
    governor_settings,
    plan_days,
)
from campaign.report.planning_order import (
    RULES,
    disturbance_size,
    head_changes,
    head_m,
    order_tests,
)
from campaign.report.strokes import STROKE_TOLERANCE_PCT, stroke_check, stroke_warnings

from .conftest import example_data, write_plan


def pages_text(path):
    return [" ".join((p.extract_text() or "").split()) for p in PdfReader(path).pages]


def numbers(day):
    return [p.test.number for p in day.tests]


def example_plan(tmp_path, change=None):
    data = example_data()
    if change is not None:
        change(data)
    return load_plan(write_plan(data, tmp_path))


# ----------------------------------------------------------------- the order rules


def test_the_example_days_follow_the_methodology(tmp_path):
    plan = example_plan(tmp_path)
    days = plan_days(plan)
    # Day 1: steps -0.001, +0.001, -0.005, +0.005 pu; the frequency ramps (-, +), then the
    # gate-control ramps (closing, opening); the plan's YAML runs +/-0.005 before +/-0.001
    assert numbers(days[0]) == [9, 8, 1, 7, 11, 10, 13, 12]
    assert numbers(days[1]) == [2, 3]  # the sweep before the sinus
    # Day 3: at 61 m the load steps -1 %, +1 %, -5 %, +5 %; then 66 m, the PSS test last
    assert numbers(days[2]) == [15, 14, 16, 4, 6, 5]
    assert [head_m(plan, p.test) for p in days[2].tests] == [61] * 4 + [66] * 2
    assert head_changes(plan, [p.test for p in days[2].tests]) == 1


def test_every_day_small_to_large_and_one_stretch_per_head(tmp_path):
    plan = example_plan(tmp_path)
    for day in plan_days(plan):
        heads = [head_m(plan, p.test) for p in day.tests]
        stretches = [h for i, h in enumerate(heads) if i == 0 or heads[i - 1] != h]
        assert len(stretches) == len(set(stretches)), (day.number, heads)  # never 61-66-61
        for h in set(heads):
            by_kind = {}
            for p in day.tests:
                if head_m(plan, p.test) == h and not p.test.pss:
                    by_kind.setdefault(p.test.disturbance.kind, []).append(
                        abs(disturbance_size(p.test.disturbance)))
            for kind, sizes in by_kind.items():
                assert sizes == sorted(sizes), (day.number, kind, sizes)


def test_a_shuffled_plan_gives_the_same_planning(tmp_path):
    reference = [numbers(d) for d in plan_days(example_plan(tmp_path / "a"))]

    def shuffle(data):
        random.Random(20270308).shuffle(data["tests"])

    shuffled = example_plan(tmp_path / "b", shuffle)
    assert [t.number for t in shuffled.tests] != sorted(t.number for t in shuffled.tests)
    assert [numbers(d) for d in plan_days(shuffled)] == reference

    # without days: the placement itself does not depend on the YAML's order either
    def no_days(seed=None):
        def change(data):
            for t in data["tests"]:
                t.pop("day", None)
            if seed is not None:
                random.Random(seed).shuffle(data["tests"])
        return change

    free = [numbers(d) for d in plan_days(example_plan(tmp_path / "c", no_days()))]
    for seed in (1, 2, 3):
        got = plan_days(example_plan(tmp_path / f"d{seed}", no_days(seed)))
        assert [numbers(d) for d in got] == free


def test_heads_together_settings_and_pss_after_the_plans(tmp_path):
    def change(data):
        by = {t["number"]: t for t in data["tests"]}
        for n in (4, 14, 15, 16):  # the 61 m load steps and the 66 m ones interleaved
            by[n]["day"] = 3
        by[15]["operating_point"]["gross_head_m"] = 66
        by[14]["governor"] = {"kp": 3.0}  # a repeat with another gain
        by[16]["governor"] = {"kp": 2.0}  # the plan's own value: no change

    plan = example_plan(tmp_path, change)
    day3 = [p.test for p in plan_days(plan)[2].tests]
    # the plan's 61 m first: -5 %, +5 %, then the Kp = 3 repeat (+1 %); then 66 m: -1 %,
    # +5 %, the PSS test last
    assert [t.number for t in day3] == [16, 4, 14, 15, 6, 5]
    assert head_changes(plan, day3) == 1
    assert order_tests(plan, reversed(day3)) == day3


def test_the_plans_head_first_then_the_nearest(tmp_path):
    heads = {1: 66, 7: 58, 8: 61, 9: 64, 10: 55}  # the plan's head is 61 m

    def change(data):
        for t in data["tests"]:
            if t["number"] in heads:
                t["operating_point"]["gross_head_m"] = heads[t["number"]]

    plan = example_plan(tmp_path, change)
    tests = [plan.test(n) for n in heads]
    # 58 and 64 m as near: the lower first
    assert [head_m(plan, t) for t in order_tests(plan, tests)] == [61, 58, 64, 66, 55]


def test_a_pair_of_one_size_together_negative_first(tmp_path):
    plan = example_plan(tmp_path)
    steps = [plan.test(n) for n in (7, 1, 8, 9)]
    assert [t.number for t in order_tests(plan, steps)] == [9, 8, 1, 7]
    assert [disturbance_size(t.disturbance) for t in order_tests(plan, steps)] == [
        -0.001, 0.001, -0.005, 0.005]
    ramps = [plan.test(n) for n in (10, 11)]  # a ramp's size: rate x duration
    assert [disturbance_size(t.disturbance) for t in ramps] == pytest.approx([0.005, -0.005])
    assert disturbance_size(plan.test(12).disturbance) == pytest.approx(0.05)
    assert disturbance_size(plan.test(2).disturbance) == 0.005  # a sweep's crest
    assert disturbance_size(SimpleNamespace(kind="file", target="load")) is None


# ----------------------------------------------------------------- the stroke check


def test_stroke_check_known_answers():
    w = stroke_check(5, 76.0, 68.43, 81.0, 66.0)
    assert w is not None and w.difference_pct == pytest.approx(7.57)
    assert w.text == ("Test #5: planned initial stroke 76.0 %, model 68.4 % at 81 MW and 66 m "
                      "gross head (7.6 points apart, more than 3): check the stroke calibration "
                      "or the turbine characteristic before the test")
    assert stroke_check(1, 73.0, 71.52, 75.0, 61.0) is None  # 1.5 points: within
    assert stroke_check(1, 73.0, 73.0 - STROKE_TOLERANCE_PCT, 75.0, 61.0) is None
    assert stroke_check(1, 73.0, 69.9, 75.0, 61.0) is not None  # 3.1 points
    assert stroke_check(1, 60.0, 63.5, 75.0, 61.0).difference_pct == pytest.approx(-3.5)
    assert stroke_check(10, None, 71.5, 75.0, 61.0) is None  # no planned stroke
    assert stroke_check(1, 73.0, 71.5, 75.0, 61.0, tolerance_pct=1.0) is not None


def test_the_example_warns_of_tests_5_and_6(tmp_path):
    warnings = stroke_warnings(example_plan(tmp_path))
    assert [w.test for w in warnings] == [5, 6]
    for w in warnings:
        assert w.planned_pct == 76 and w.model_pct == pytest.approx(68.43, abs=0.01)
        assert (w.power_mw, w.gross_head_m) == (81, 66)
        assert "76.0 %" in w.text and "68.4 %" in w.text and "7.6 points" in w.text


# ----------------------------------------------------------------- governor settings


def test_governor_settings_mark_the_tests_changes(tmp_path):
    def change(data):
        next(t for t in data["tests"] if t["number"] == 14)["governor"] = {
            "kp": 3.0, "permanent_droop_pu": 0.04, "kd_s": 0.3}

    plan = example_plan(tmp_path, change)
    shown = {s.name: (s.value, s.changed) for s in governor_settings(plan, plan.test(14))}
    assert shown == {"Kp": ("3", True), "Ki": ("0.4 /s", False), "Kd": ("0.3 s", False),
                     "Td": ("0.2 s", False), "R": ("4 %", True), "feedback": ("gate", False),
                     "PSS": ("off", False)}
    t1 = {s.name: s for s in governor_settings(plan, plan.test(1))}
    assert (t1["feedback"].value, t1["feedback"].changed) == ("power", True)
    assert not t1["Kp"].changed and t1["R"].value == "5 %"
    t5 = {s.name: s for s in governor_settings(plan, plan.test(5))}
    assert (t5["PSS"].value, t5["PSS"].changed) == ("on", True)


# ----------------------------------------------------------------- the printout


def test_first_page_then_one_page_per_day(tmp_path):
    data = example_data()
    next(t for t in data["tests"] if t["number"] == 14)["governor"] = {"kp": 3.0}
    plan_path = write_plan(data, tmp_path)
    plan = load_plan(plan_path)
    out = render_planning(plan_path, tmp_path / "planning.pdf", keep_html=True)
    pages = pages_text(out.pdf)
    assert out.pages == plan.campaign.days + 1 == len(pages)
    first, day_pages = pages[0], pages[1:]
    assert "How the tests are ordered" in first
    for rule in RULES:
        assert rule in first, rule
    assert "Initial stroke: plan against model" in first
    assert "Test #5: planned initial stroke 76.0 %, model 68.4 %" in first
    assert "Test #6: planned initial stroke 76.0 %, model 68.4 %" in first
    assert out.warnings == [w.text for w in stroke_warnings(plan)]
    assert "Preparation data still missing" in first
    assert "Source of the frequency/speed signal" in first
    assert "#9, #8, #1, #7, #11, #10, #13, #12" in first and "61 m → 66 m" in first
    days = plan_days(plan)
    for page, day in zip(day_pages, days, strict=True):
        assert f"Day {day.number}: " in page and day.date.isoformat() in page
        shown = [int(n) for n in re.findall(r"\d:\d\d–\d+:\d\d \d+ min: [\d.]+ \+ [\d.]+ \+ "
                                             r"[\d.]+ #(\d+) ", page)]
        assert shown == numbers(day)
        assert "Recorded (fill in)" in page
        for column in RECORD_COLUMNS:
            assert column in page, (day.number, column)
        assert page.count("Kp ") == len(day.tests) and page.count("PSS o") == len(day.tests)
        for p in day.tests:
            assert f"Delta P0 = {p.test.panel.delta_p0_mw:g} MW" in page
    assert "then 66 m (#6, #5): 1 head change" in day_pages[2]
    assert day_pages[2].count("Stroke warning: 7.6 points from the model's") == 2
    assert "Stroke warning" not in day_pages[0] + day_pages[1]
    assert "feedback power" in day_pages[0] and "PSS on" in day_pages[2]
    assert not any("OVER ITS HOURS" in p for p in pages)
    # highlighted: the test's own values only
    html = out.html.read_text()
    rows = {int(m[1]): m[0] for m in re.finditer(r'<tr class="test">.*?#(\d+)</strong>.*?</tr>',
                                                   html, re.S)}
    changed = {n: re.findall(r'<span class="setting changed">([^<]+)</span>', row)
               for n, row in rows.items()}
    assert changed[14] == ["Kp 3"] and changed[5] == ["PSS on"]
    assert changed[9] == ["feedback power"] and changed[4] == [] and changed[2] == []


def test_duration_is_record_plus_settling_plus_setup(tmp_path):
    plan = example_plan(tmp_path)
    t = plan.test(2)
    p = estimate(t)
    assert p.total_min == t.duration_s / 60 + SETTLING_MARGIN_MIN + t.setup_min


def test_a_day_over_its_hours_is_flagged(tmp_path):
    data = example_data()
    data["campaign"]["hours_per_day"] = 2
    plan_path = write_plan(data, tmp_path)
    days = plan_days(load_plan(plan_path))
    assert days[0].over and days[0].over_min > 0
    out = render_planning(plan_path, tmp_path / "planning.pdf")
    pages = pages_text(out.pdf)
    assert "OVER ITS HOURS" in pages[1] and "OVER by 1:12 h" in pages[0]
    assert len(pages) == 4


def test_tests_without_a_day_fill_the_days_with_room(tmp_path):
    data = example_data()
    data["campaign"]["hours_per_day"] = 4
    for t in data["tests"]:
        t.pop("day", None)
    plan = load_plan(write_plan(data, tmp_path))
    days = plan_days(plan)
    placed = [n for d in days for n in numbers(d)]
    assert sorted(placed) == sorted(t.number for t in plan.tests)
    assert not any(d.over for d in days)
    # in the planning's order, the first day filled first
    order = [t.number for t in order_tests(plan, plan.tests)]
    first = numbers(days[0])
    assert first == order[:len(first)] and len(first) >= 2
    assert first[:4] == [9, 8, 1, 7]  # the frequency steps, small to large
    nxt = plan.test(order[len(first)])
    assert days[0].total_min + estimate(nxt).total_min > days[0].capacity_min
    # 66 m's tests are one stretch of the last day they reach
    for d in days:
        assert head_changes(plan, [p.test for p in d.tests]) <= 1
