"""``load_plan``/``parse_plan``: the example loads; every bad input is one line naming the file,
the line, the key and what is expected."""

from __future__ import annotations

import hashlib
import re

import numpy as np
import pytest

from campaign.errors import CampaignError, PlanError
from campaign.plan import Plan, load_plan, parse_plan, plan_checksum

from .cases import BAD_PLANS, EXAMPLE, example_text, line_of, replace


def test_example_plan_loads():
    plan = load_plan(EXAMPLE)
    assert isinstance(plan, Plan)
    assert [t.number for t in plan.tests] == list(range(1, 17))
    assert plan.unit.rated_turbine_power_mw == 95
    assert plan.tests[0].disturbance.kind == "frequency_step"
    assert plan.tests[0].disturbance.amplitude_pu == -0.005
    assert plan.tests[3].mode == "closed_loop"


def test_load_plan_accepts_str_path():
    assert load_plan(str(EXAMPLE)) == load_plan(EXAMPLE)


@pytest.mark.parametrize("case", BAD_PLANS, ids=lambda c: c.id)
def test_bad_plan_gives_one_line(case, tmp_path):
    path, text = case.write(tmp_path)
    with pytest.raises(PlanError, match=case.pattern(path, text)) as info:
        load_plan(path)
    message = str(info.value)
    assert "\n" not in message
    assert "Traceback" not in message
    assert isinstance(info.value, ValueError) and isinstance(info.value, CampaignError)


def test_parse_plan_names_its_source():
    bad = replace("valve_time_constant_s: 0.05", "valve_time_constant_s: -0.1")(example_text())
    line = line_of(bad, "valve_time_constant_s")
    with pytest.raises(PlanError, match=rf"^site/unit1\.yaml:{line}: servo\.valve_time_constant_s: "):
        parse_plan(bad, source="site/unit1.yaml")


def test_yaml_error_names_the_line_and_where_the_construct_began():
    bad = replace("  rated_mva: 100\n", "  rated_mva: [100\n")(example_text())
    opened = line_of(bad, r"rated_mva: \[100")
    with pytest.raises(
        PlanError,
        match=rf"^p\.yaml:{opened + 1}: YAML syntax error: .*flow sequence \(from line {opened}\)\)$",
    ):
        parse_plan(bad, source="p.yaml")


def test_first_error_is_reported_with_the_count_of_the_others():
    bad = replace("  rated_flow_m3s: 170\n", "")(example_text())
    bad = replace("valve_time_constant_s: 0.05", "valve_time_constant_s: -0.1")(bad)
    with pytest.raises(PlanError, match=r"unit\.rated_flow_m3s: missing key; .* \(and 1 more\)$"):
        parse_plan(bad, source="p.yaml")


def test_comment_only_file_is_empty():
    with pytest.raises(PlanError, match=r"^p\.yaml:1: \(top level\): the file is empty; expected"):
        parse_plan("# nothing yet\n", source="p.yaml")


def test_scalar_file_is_not_a_plan():
    with pytest.raises(PlanError, match=r"^p\.yaml:1: \(top level\): the file is a YAML number \(5\)"):
        parse_plan("5\n", source="p.yaml")


def test_two_documents_are_a_syntax_error():
    text = example_text() + "---\nmore: 1\n"
    line = len(text.splitlines()) - 1
    with pytest.raises(
        PlanError, match=rf"^p\.yaml:{line}: YAML syntax error: but found another document"
    ):
        parse_plan(text, source="p.yaml")


def test_null_value_is_reported_as_empty(tmp_path):
    bad = replace("  rated_mva: 100\n", "  rated_mva:\n")(example_text())
    with pytest.raises(
        PlanError, match=r"unit\.rated_mva: got null \(an empty value\); expected a valid number"
    ):
        parse_plan(bad, source="p.yaml")


def test_key_path_inside_a_list_of_mappings():
    bad = replace("{name: penstock, length_m: 180", "{name: penstock, length_m: -180")(example_text())
    line = line_of(bad, "length_m: -180")
    with pytest.raises(
        PlanError,
        match=rf"^p\.yaml:{line}: unit\.conduits\[1\]\.length_m: got -180; expected a value "
        r"greater than 0$",
    ):
        parse_plan(bad, source="p.yaml")


def test_not_utf8(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(example_text().replace("Unit 1", "Unit \u00e9").encode("latin-1"))
    line = line_of(example_text(), "Unit 1")
    with pytest.raises(PlanError, match=rf"^{re.escape(str(path))}:{line}: cannot read the plan: "
                       r"byte \d+ is not UTF-8; expected a UTF-8 text file$"):
        load_plan(path)


def test_folder_is_not_a_plan(tmp_path):
    with pytest.raises(PlanError, match=rf"^{re.escape(str(tmp_path))}: is a folder; expected"):
        load_plan(tmp_path)


def test_plan_checksum_is_sha256_of_the_bytes():
    assert plan_checksum(EXAMPLE) == hashlib.sha256(EXAMPLE.read_bytes()).hexdigest()


def test_recursive_alias():
    with pytest.raises(PlanError, match=r"^p\.yaml:1: campaign\.x: the alias refers to a mapping "
                       r"or list that contains it; expected a tree of keys"):
        parse_plan("campaign: &a {x: *a}\n", source="p.yaml")


def test_tagged_scalar_that_cannot_be_built():
    bad = replace("  rated_mva: 100\n", "  rated_mva: !!int abc\n")(example_text())
    line = line_of(bad, "rated_mva")
    with pytest.raises(PlanError, match=rf"^p\.yaml:{line}: unit\.rated_mva: got 'abc', which YAML "
                       r"cannot read as an integer \(.*\); expected an integer$"):
        parse_plan(bad, source="p.yaml")


def test_python_tags_are_refused():
    bad = replace("  rated_mva: 100\n", "  rated_mva: !!python/object/apply:os.getcwd []\n")(
        example_text()
    )
    with pytest.raises(PlanError, match=r"YAML syntax error: could not determine a constructor"):
        parse_plan(bad, source="p.yaml")


def test_damaged_files_give_a_plan_error_never_another_exception():
    # cut the example at many places and drop single characters: whatever breaks, it is a
    # PlanError of one line (or, by chance, still a valid plan)
    text = example_text()
    rng = np.random.default_rng(7)
    variants = [text[:n] for n in rng.integers(0, len(text), 40)]
    variants += [text[:n] + text[n + 1 :] for n in rng.integers(0, len(text), 40)]
    errors = 0
    for variant in variants:
        try:
            parse_plan(variant, source="p.yaml")
        except PlanError as exc:
            errors += 1
            assert "\n" not in str(exc) and str(exc).startswith("p.yaml")
    assert errors > 40
