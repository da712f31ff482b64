"""The daily planning: one page per day, tests in order, an overfull day flagged."""

from __future__ import annotations

import re

from pypdf import PdfReader

from campaign.plan import load_plan
from campaign.report import render_planning
from campaign.report.planning import SETTLING_MARGIN_MIN, estimate, plan_days

from .conftest import example_data, write_plan


def pages_text(path):
    return [" ".join((p.extract_text() or "").split()) for p in PdfReader(path).pages]


def test_one_page_per_day_tests_in_order(tmp_path):
    plan_path = write_plan(example_data(), tmp_path)
    plan = load_plan(plan_path)
    out = render_planning(plan_path, tmp_path / "planning.pdf")
    pages = pages_text(out.pdf)
    assert out.pages == plan.campaign.days == len(pages)
    days = plan_days(plan)
    order = [t.number for t in plan.tests]
    for page, day in zip(pages, days, strict=True):
        assert f"Day {day.number}: " in page and day.date.isoformat() in page
        shown = [int(n) for n in re.findall(r"\d:\d\d–\d+:\d\d #(\d+) ", page)]
        assert shown == [p.test.number for p in day.tests]
        assert shown == sorted(shown, key=order.index)
        for p in day.tests:
            assert f"Delta P0 = {p.test.panel.delta_p0_mw:g} MW" in page
    assert sum(len(d.tests) for d in days) == len(plan.tests)
    assert "Preparation data still missing" in pages[0]
    assert "Source of the frequency/speed signal" in pages[0]
    assert all("Preparation data still missing" not in p for p in pages[1:])
    assert not any("OVER ITS HOURS" in p for p in pages)


def test_duration_is_record_plus_settling_plus_setup():
    plan = load_plan(write_plan(example_data(), __import__("pathlib").Path(
        __import__("tempfile").mkdtemp())))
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
    assert "OVER ITS HOURS" in pages[0]
    assert len(pages) == 3


def test_tests_without_a_day_fill_the_days_with_room(tmp_path):
    data = example_data()
    data["campaign"]["hours_per_day"] = 4
    for t in data["tests"]:
        t.pop("day", None)
    days = plan_days(load_plan(write_plan(data, tmp_path)))
    placed = [p.test.number for d in days for p in d.tests]
    order = [t["number"] for t in data["tests"]]
    assert sorted(placed) == sorted(order)
    assert not any(d.over for d in days)
    # in the plan's order, the first day filled first
    first = [p.test.number for p in days[0].tests]
    assert first == order[:len(first)] and len(first) >= 2
    nxt = data["tests"][len(first)]
    assert days[0].total_min + estimate(load_plan(write_plan(data, tmp_path)).test(
        nxt["number"])).total_min > days[0].capacity_min
