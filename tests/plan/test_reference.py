from pathlib import Path

from campaign.plan.reference import plan_format_markdown

DOC = Path(__file__).resolve().parents[2] / "docs" / "plan-format.md"


def test_the_committed_plan_format_is_up_to_date():
    # regenerate with: python -m campaign.plan.reference > docs/plan-format.md
    assert DOC.read_text() == plan_format_markdown()


def test_every_key_of_the_example_is_documented():
    text = plan_format_markdown()
    for key in ("rated_turbine_power_mw", "water_starting_time_s", "opening_rate_pu_per_s",
                "permanent_droop_pu", "dpm_dw_pu", "load_voltage_coefficient_np",
                "wave_travel_time_s", "delta_p0_mw", "disturbance_time_s"):
        assert f"`{key}`" in text
