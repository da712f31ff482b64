"""Plans made from ``plans/example.yaml``, shared by the loader's, the runner's and the CLI's
tests: a short plan that runs in a second, and bad plans made by editing the example's text.

Each case gives the edit, the key path the one-line error must name, the line it must point
at (a regular expression matching that line of the edited text) and what the message must say
is expected.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import yaml

EXAMPLE = Path(__file__).resolve().parents[2] / "plans" / "example.yaml"


def example_text() -> str:
    return EXAMPLE.read_text(encoding="utf-8")


SHORT_DURATION_S = 30.0


def short_plan(folder: Path, numbers=(1, 4), change=None) -> Path:
    """The example plan with only the tests ``numbers``, each ``SHORT_DURATION_S`` long.

    The recordings the example's tests declare keep pointing at the example's files.
    """
    data = yaml.safe_load(example_text())
    data["tests"] = [t for t in data["tests"] if t["number"] in numbers]
    for t in data["tests"]:
        t["duration_s"] = SHORT_DURATION_S
        if t.get("recording"):
            t["recording"]["file"] = str(EXAMPLE.parent / t["recording"]["file"])
    if change is not None:
        change(data)
    path = folder / "short.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def unreachable_test_2(data: dict) -> None:
    """A change for :func:`short_plan`: 200 MW for test 2 of a 95 MW unit."""
    data["tests"][1]["operating_point"] = {"power_mw": 200}


def leftovers(folder: Path) -> list[str]:
    """What a run left in ``folder`` besides the plan files (``out``, ``.out.partial-...``)."""
    return sorted(p.name for p in folder.iterdir() if p.suffix != ".yaml")


def replace(old: str, new: str, count: int = 1) -> Callable[[str], str]:
    """An edit replacing the first ``count`` occurrences of ``old`` (which must be there)."""

    def edit(text: str) -> str:
        assert text.count(old) >= count, f"{old!r} is not in the example plan"
        return text.replace(old, new, count)

    return edit


def round_trip(change: Callable[[dict], None]) -> Callable[[str], str]:
    """An edit on the parsed plan, dumped back to YAML."""

    def edit(text: str) -> str:
        data = yaml.safe_load(text)
        change(data)
        return yaml.safe_dump(data, sort_keys=False)

    return edit


def line_of(text: str, pattern: str, occurrence: int = 0) -> int:
    """1-based number of the ``occurrence``-th line that matches ``pattern``."""
    found = [i + 1 for i, line in enumerate(text.splitlines()) if re.search(pattern, line)]
    assert len(found) > occurrence, f"no line {occurrence} matching {pattern!r}"
    return found[occurrence]


@dataclass(frozen=True)
class BadPlan:
    id: str
    edit: Callable[[str], str | bytes] | None
    """Example text -> bad text (or bytes, written as they are); None: no file at all."""
    key: str | None
    """Key path the message names, e.g. ``unit.rated_flow_m3s``."""
    line: tuple[str, int] | int | None
    """(pattern, occurrence) of the line the message names in the edited text, or its number."""
    expected: str
    """Regular expression of the rest of the message (what was wrong, what is expected)."""

    def write(self, folder: Path) -> tuple[Path, str | None]:
        """Write the bad plan into ``folder``; return its path and its text."""
        path = folder / f"{self.id}.yaml"
        if self.edit is None:
            return path, None
        text = self.edit(example_text())
        if isinstance(text, bytes):
            path.write_bytes(text)
            return path, None
        path.write_text(text, encoding="utf-8")
        return path, text

    def location(self, path: Path, text: str | None) -> str:
        """``file:line`` (or ``file``) as the message must begin."""
        if isinstance(self.line, int):
            return f"{path}:{self.line}"
        if self.line is not None:
            return f"{path}:{line_of(text, *self.line)}"
        return str(path)

    def pattern(self, path: Path, text: str | None) -> str:
        """The whole one-line message, as a regular expression."""
        out = "^" + re.escape(self.location(path, text)) + ": "
        if self.key is not None:
            out += re.escape(self.key) + ": "
        return out + f".*{self.expected}.*$"


TABLE_MM = """\
  characteristics:
    table:
      stroke_mm: [0, 150, 300, 512]
      flow_m3s: [10, 60, 120, 170]
      power_mw: [1, 30, 70, 95]
"""
POLYNOMIAL = re.compile(r"^  characteristics:\n(?:    .*\n)+", re.M)


def characteristics(block: str) -> Callable[[str], str]:
    """An edit replacing the unit's polynomial characteristics by ``block``."""

    def edit(text: str) -> str:
        new, n = POLYNOMIAL.subn(block, text, count=1)
        assert n == 1
        return new

    return edit


def in_test(number: int, old: str, new: str) -> Callable[[str], str]:
    """An edit replacing the first ``old`` inside test #number's entry (which must hold it)."""

    def edit(text: str) -> str:
        start = text.index(f"  - number: {number}\n")
        end = text.find("\n  - number: ", start + 1)
        end = len(text) if end < 0 else end
        block = text[start:end]
        assert old in block, f"{old!r} is not in test #{number}"
        return text[:start] + block.replace(old, new, 1) + text[end:]

    return edit


def alias_bomb(levels: int = 9) -> str:
    """A "billion laughs": each list holds its predecessor ten times (10**levels values)."""
    lines = ["a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]")
    return "\n".join(lines) + "\n"


def drop_section(name: str) -> Callable[[str], str]:
    """An edit removing a top-level section and its comment-free body."""

    def edit(text: str) -> str:
        new, n = re.subn(rf"^{name}:.*\n(?:(?:  .*)?\n)*", "", text, count=1, flags=re.M)
        assert n == 1
        return new

    return edit


BAD_PLANS = [
    BadPlan(
        "missing_key",
        replace("  rated_flow_m3s: 170\n", ""),
        "unit.rated_flow_m3s",
        (r"^unit:", 0),
        r"missing key; expected rated_flow_m3s: Rated flow Qr \[m3/s\]",
    ),
    BadPlan(
        "unknown_key",
        replace("  rated_net_head_m: 60\n", "  rated_net_head_m: 60\n  rated_head_ft: 197\n"),
        "unit.rated_head_ft",
        (r"^  rated_head_ft:", 0),
        r"unknown key 'rated_head_ft' .*did you mean 'rated_net_head_m'",
    ),
    BadPlan(
        "wrong_unit_key",
        replace("  valve_time_constant_s: 0.05", "  valve_time_constant_ms: 50"),
        "servo.valve_time_constant_ms",
        (r"valve_time_constant_ms", 0),
        r"unknown key .*did you mean 'valve_time_constant_s'\?",
    ),
    BadPlan(
        "string_for_number",
        replace("amplitude_pu: -0.005", "amplitude_pu: five"),
        "tests[0].disturbance.amplitude_pu",
        (r"amplitude_pu: five", 0),
        r"got 'five'; expected a valid number \(Step of injected frequency deviation \[pu\]\)",
    ),
    BadPlan(
        "unit_in_value",
        replace("  rated_turbine_power_mw: 95\n", "  rated_turbine_power_mw: 95 MW\n"),
        "unit.rated_turbine_power_mw",
        (r"rated_turbine_power_mw", 0),
        r"got '95 MW'; expected a valid number \(Rated turbine power \[MW\]",
    ),
    BadPlan(
        "markup_in_a_value",  # rich markup must not swallow it or raise MarkupError in the CLI
        replace("  rated_mva: 100\n", '  rated_mva: "[/b] [m3/s]"\n'),
        "unit.rated_mva",
        (r"rated_mva:", 0),
        r"got '\[/b\] \[m3/s\]'; expected a valid number \(Generator rated apparent power \[MVA\]\)$",
    ),
    BadPlan(
        "negative_time_constant",
        replace("valve_time_constant_s: 0.05", "valve_time_constant_s: -0.1"),
        "servo.valve_time_constant_s",
        (r"valve_time_constant_s: -0.1", 0),
        r"got -0.1; expected a value greater than or equal to 0$",
    ),
    BadPlan(
        "infinite_duration",
        replace("    duration_s: 300\n", "    duration_s: .inf\n"),
        "tests[0].duration_s",
        (r"duration_s: \.inf", 0),
        r"got inf; expected a finite number \(Record length \[s\]\)",
    ),
    BadPlan(
        "table_stroke_mm_outside_calibration",
        characteristics(TABLE_MM),
        "unit.characteristics.table.stroke_mm",
        (r"stroke_mm: \[0,", 0),
        r"\[0\.0\] outside the stroke calibration; expected strokes from stroke_closed_mm "
        r"\(12 mm\) to stroke_open_mm \(512 mm\)",
    ),
    BadPlan(
        "table_stroke_pct_above_100",
        characteristics(TABLE_MM.replace("stroke_mm: [0, 150, 300, 512]", "stroke_pct: [10, 50, 90, 110]")),
        "unit.characteristics.table.stroke_pct",
        (r"stroke_pct: \[10,", 0),
        r"\[110\.0\] outside the stroke calibration; expected strokes from 0 % .* to 100 %",
    ),
    BadPlan(
        "table_flow_not_increasing",
        characteristics(TABLE_MM.replace("[0, 150", "[12, 150").replace("[10, 60, 120", "[10, 60, 50")),
        "unit.characteristics.table.flow_m3s",
        (r"flow_m3s: \[10, 60, 50", 0),
        r"row 3 \(50\) is not above row 2 \(60\); expected values that increase strictly",
    ),
    BadPlan(
        "operating_stroke_above_100",
        replace("{power_mw: 75, stroke_pct: 73}", "{power_mw: 75, stroke_pct: 120}"),
        "tests[0].operating_point.stroke_pct",
        (r"stroke_pct: 120", 0),
        r"got 120; expected a value less than or equal to 100$",
    ),
    BadPlan(
        "yaml_syntax_error",
        replace("  rated_mva: 100\n", "  rated_mva: 100: MVA\n"),
        None,
        (r"rated_mva: 100: MVA", 0),
        r"YAML syntax error: mapping values are not allowed here \(column \d+\)",
    ),
    BadPlan(
        "yaml_unclosed_bracket",
        replace("  rated_mva: 100\n", "  rated_mva: [100\n"),
        None,
        (r"^  rated_turbine_power_mw", 0),
        r"YAML syntax error: expected ',' or '\]', but got ':' .*"
        r"while parsing a flow sequence \(from line \d+\)",
    ),
    BadPlan(
        "yaml_tab",
        replace("  kp: 2.0\n", "\tkp: 2.0\n"),
        None,
        (r"^\tkp", 0),
        r"YAML syntax error: .*indent with spaces, not tabs",
    ),
    BadPlan(
        "impossible_date",  # YAML reads it as a timestamp, then fails to build the date
        replace("start_date: 2027-03-08", "start_date: 2027-13-45"),
        "campaign.start_date",
        (r"start_date: 2027-13-45", 0),
        r"got '2027-13-45', which YAML cannot read as a date \(month must be in 1\.\.12\); "
        r"expected a date \(YYYY-MM-DD\)$",
    ),
    BadPlan(
        "yaml_duplicate_key",
        replace("  kp: 2.0\n", "  kp: 2.0\n  kp: 3.0\n"),
        "governor.kp",
        (r"^  kp: 3.0", 0),
        r"duplicate key \(first given at line \d+\); expected each key once$",
    ),
    BadPlan(
        "duplicate_test_numbers",
        replace("  - number: 2\n", "  - number: 1\n"),
        "tests[1].number",
        (r"^  - number: 1$", 1),
        r"test #1 is repeated \(also tests\[0\]\); expected each test number once",
    ),
    BadPlan(
        "closed_loop_disturbance_in_open_loop",
        replace(
            "{kind: frequency_step, amplitude_pu: -0.005}", "{kind: load_step, amplitude_pu: 0.05}"
        ),
        "tests[0].disturbance.kind",
        (r"kind: load_step, amplitude_pu: 0.05", 0),
        r"'load_step' is a closed-loop disturbance but the test's mode is open_loop; "
        r"expected mode closed_loop",
    ),
    BadPlan(
        "unknown_disturbance_kind",
        replace("{kind: frequency_step, amplitude_pu: -0.005}", "{kind: frequency_jump, amplitude_pu: -0.005}"),
        "tests[0].disturbance.kind",
        (r"kind: frequency_jump", 0),
        r"unknown disturbance kind 'frequency_jump'; expected kind: one of frequency_step, "
        r"frequency_ramp, frequency_sweep, sinus, gate_ramp, load_step, file, playback$",
    ),
    BadPlan(
        "disturbance_without_kind",
        replace("{kind: frequency_step, amplitude_pu: -0.005}", "{amplitude_pu: -0.005}"),
        "tests[0].disturbance.kind",
        (r"disturbance: \{amplitude_pu: -0.005\}", 0),
        r"missing key; expected kind: one of frequency_step, .*, file, playback$",
    ),
    BadPlan(
        "pss_test_without_pss_section",
        drop_section("pss"),
        "tests[4].pss",
        (r"^    pss: true", 0),
        r"test #5 has pss: true but the plan has no 'pss' section; expected a 'pss' section",
    ),
    BadPlan(
        "pss_in_open_loop",
        replace("    feedback: power\n", "    feedback: power\n    pss: true\n"),
        "tests[0].pss",
        (r"^    pss: true", 0),
        r"needs mode closed_loop .*; expected pss: false in open loop",
    ),
    BadPlan(
        "unknown_signal_in_anticipated",
        replace("        signal: TU_pelec\n", "        signal: TU_pelek\n"),
        "tests[0].anticipated[0].signal",
        (r"signal: TU_pelek", 0),
        r"unknown signal 'TU_pelek' \(did you mean 'TU_pelec'\?\); expected one of freq_dev, "
        r"pid_out, gate, TU_pelec",
    ),
    BadPlan(
        "elastic_segments_too_fine",
        replace(
            "steady_state:\n",
            "extensions:\n  elastic_water_column: {wave_travel_time_s: 0.002, segments: 64}\n\n"
            "steady_state:\n",
        ),
        "extensions.elastic_water_column.segments",
        (r"segments: 64", 0),
        r"64 segments of 3.125e-05 s travel time each need 160 sub-steps of simulation.step_s "
        r"0.001 s; expected at most 100: fewer segments or a smaller step_s",
    ),
    BadPlan(
        "no_water_starting_time",
        round_trip(lambda d: d["unit"].pop("conduits")),
        "unit.water_starting_time_s",
        (r"^unit:", 0),
        r"missing, and no conduits to compute it; expected water_starting_time_s \[s\] or the "
        r"conduits \(Equation 1\)",
    ),
    BadPlan(
        "start_after_end",
        replace("    start_s: 10\n    duration_s: 300\n", "    start_s: 400\n    duration_s: 300\n"),
        "tests[0].start_s",
        (r"start_s: 400", 0),
        r"400 s is not before duration_s \(300 s\); expected the disturbance to start within",
    ),
    BadPlan(
        "section_not_a_mapping",
        round_trip(lambda d: d.__setitem__("servo", 8.0)),
        "servo",
        (r"^servo:", 0),
        r"got 8.0; expected a mapping of keys",
    ),
    BadPlan(
        "empty_file",
        lambda text: "",
        "(top level)",
        1,
        r"the file is empty; expected a plan: a YAML mapping with the keys campaign, unit, "
        r"governor, servo and tests$",
    ),
    BadPlan(
        "yaml_list",
        lambda text: "- campaign\n- unit\n",
        "(top level)",
        (r"^- campaign", 0),
        r"the file is a YAML list; expected a plan: a YAML mapping",
    ),
    BadPlan(
        "missing_file",
        None,
        None,
        None,
        r"no such plan file; expected the path of a plan's YAML file$",
    ),
    # ------------------------------------------------ values a later command needs
    BadPlan(  # `campaign report` died in analysis/filters.py: ValueError
        "filter_cutoff_above_nyquist",
        in_test(1, "    duration_s: 300\n", "    duration_s: 300\n    filter_cutoff_hz: 80\n"),
        "tests[0].filter_cutoff_hz",
        (r"filter_cutoff_hz: 80", 0),
        r"test #1: 80 Hz is not below the record's Nyquist frequency \(simulation\.sample_rate_hz "
        r"100 Hz -> fs/2 = 50 Hz\); expected 0 < filter_cutoff_hz < fs/2$",
    ),
    BadPlan(
        "sweep_above_nyquist",
        replace("end_hz: 5.0", "end_hz: 60.0"),
        "tests[1].disturbance.end_hz",
        (r"end_hz: 60.0", 0),
        r"test #2: the sweep ends at 60 Hz, not below the record's Nyquist frequency "
        r"\(simulation\.sample_rate_hz 100 Hz -> fs/2 = 50 Hz\); expected end_hz < fs/2$",
    ),
    BadPlan(
        "sinus_above_nyquist",
        replace("{kind: sinus, frequency_hz: 0.05,", "{kind: sinus, frequency_hz: 50,"),
        "tests[2].disturbance.frequency_hz",
        (r"kind: sinus, frequency_hz: 50", 0),
        r"test #3: 50 Hz is not below the record's Nyquist frequency .*expected frequency_hz < fs/2$",
    ),
    BadPlan(
        "unknown_metric",
        replace("metric: steady_state_change", "metric: steady_change"),
        "tests[0].anticipated[0].metric",
        (r"metric: steady_change", 0),
        r"unknown metric 'steady_change' \(did you mean 'steady_state_change'\?\); expected one "
        r"of steady_state_change, initial_value, .*, stable, droop_pu, stop_time_s$",
    ),
    BadPlan(
        "metric_of_another_kind_of_test",
        replace("metric: steady_state_change", "metric: sinus_gain"),
        "tests[0].anticipated[0].metric",
        (r"metric: sinus_gain", 0),
        r"sinus_gain is computed on sinus tests only, and test #1 is a open_loop frequency_step "
        r"test; expected one of steady_state_change, ",
    ),
    BadPlan(
        "metric_on_a_signal_it_is_not_computed_on",
        replace("metric: immediate_jump\n        signal: pid_out", "metric: immediate_jump\n"
                "        signal: gate"),
        "tests[0].anticipated[1].signal",
        (r"signal: gate$", 0),
        r"immediate_jump is not computed on gate; expected one of pid_out$",
    ),
    BadPlan(
        "metric_without_its_signal",
        replace("        metric: steady_state_change\n        signal: TU_pelec\n",
                "        metric: steady_state_change\n"),
        "tests[0].anticipated[0].signal",
        (r"- text: Power will increase 10 %", 0),
        r"missing; expected the signal steady_state_change is computed on: one of freq_dev, ",
    ),
    # ------------------------------------------------ physical bounds (each crashed the simulator)
    BadPlan(  # simulator/core.py: ValueError: Maximum allowed dimension exceeded
        "huge_duration",
        replace("    duration_s: 300\n", "    duration_s: 1e300\n"),
        "tests[0].duration_s",
        (r"duration_s: 1e300", 0),
        r"got 1e\+300; expected a value less than or equal to 10800$",
    ),
    BadPlan(  # simulator/core.py: OverflowError
        "tiny_sample_rate",
        replace("  sample_rate_hz: 100\n", "  sample_rate_hz: 1e-300\n"),
        "simulation.sample_rate_hz",
        (r"sample_rate_hz: 1e-300", 0),
        r"got 1e-300; expected a value greater than or equal to 1$",
    ),
    BadPlan(  # model/steady_state.py: RuntimeError: Failed to converge
        "huge_negative_position",
        replace("  position_min_pu: 0.0\n", "  position_min_pu: -1e300\n"),
        "servo.position_min_pu",
        (r"position_min_pu: -1e300", 0),
        r"got -1e\+300; expected a value greater than or equal to -0\.5$",
    ),
    BadPlan(
        "nan_in_a_list",
        replace("flow_vs_stroke: [0.0069,", "flow_vs_stroke: [.nan,"),
        "unit.characteristics.polynomial.flow_vs_stroke[0]",
        (r"flow_vs_stroke: \[\.nan", 0),
        r"got nan; expected a finite number$",
    ),
    BadPlan(
        "too_many_samples",
        replace("simulation:\n  step_s: 0.001\n  sample_rate_hz: 100\n",
                "simulation:\n  step_s: 0.0001\n  sample_rate_hz: 10000\n"),
        "tests[0].duration_s",
        (r"duration_s: 300", 0),
        r"test #1: 300 s at simulation\.sample_rate_hz 10000 Hz is 3,000,001 samples; expected "
        r"at most 2,000,000 samples",
    ),
    BadPlan(
        "rated_flow_in_litres",
        replace("  rated_flow_m3s: 170\n", "  rated_flow_m3s: 170000\n", 1),
        "unit.rated_flow_m3s",
        (r"rated_flow_m3s: 170000", 0),
        r"got 170000; expected a value less than or equal to 5000$",
    ),
    BadPlan(
        "rated_power_inconsistent",
        replace("  rated_flow_m3s: 170\n", "  rated_flow_m3s: 1700\n", 1),
        "unit.rated_turbine_power_mw",
        (r"rated_turbine_power_mw: 95", 0),
        r"95 MW is 0\.0999 times rho g Qr Hr eta = 950\.6 MW .*; expected 0\.5 to 2 times: check "
        r"the units$",
    ),
    BadPlan(
        "gross_head_far_from_rated",
        in_test(4, "gross_head_m: 61}", "gross_head_m: 610}"),
        "tests[3].operating_point.gross_head_m",
        (r"gross_head_m: 610\}", 0),
        r"test #4: 610 m is 10\.2 times rated_net_head_m \(60 m\); expected a gross head from "
        r"0\.2 to 2 times the rated net head \(12-120 m\)$",
    ),
    BadPlan(
        "load_step_leaves_no_load",
        in_test(16, "amplitude_pu: -0.05}", "amplitude_pu: -0.9}"),
        "tests[15].disturbance.amplitude_pu",
        (r"amplitude_pu: -0\.9", 0),
        r"test #16's load step of -0\.9 pu \(-85\.5 MW\) from 81 MW leaves the island a load of "
        r"-4\.5 MW; expected a step that leaves a positive load$",
    ),
    BadPlan(
        "surge_tank_loss_above_the_units",
        replace("steady_state:\n", "extensions:\n  surge_tank: {tunnel_length_m: 2000, "
                "tunnel_area_m2: 30, tank_area_m2: 200, tunnel_head_loss_m: 3}\n\nsteady_state:\n"),
        "extensions.surge_tank.tunnel_head_loss_m",
        (r"tunnel_head_loss_m: 3", 0),
        r"3 m is more than the unit's head_loss_at_rated_flow_m \(2 m\); expected a part of it$",
    ),
    # ------------------------------------------------ the record around the disturbance
    BadPlan(  # analysis/step.py: ValueError: cannot convert float NaN to integer
        "single_sample_record",
        in_test(1, "    start_s: 10\n    duration_s: 300\n", "    start_s: 0\n    duration_s: 0.005\n"),
        "tests[0].start_s",
        (r"start_s: 0$", 0),
        r"test #1: the disturbance at 0 s leaves 0 sample\(s\) before it at "
        r"simulation\.sample_rate_hz 100 Hz; expected at least 3 samples before the disturbance "
        r"\(start_s >= 0\.03 s\)",
    ),
    BadPlan(
        "record_ends_at_the_disturbance",
        in_test(1, "    duration_s: 300\n", "    duration_s: 10.015\n"),
        "tests[0].duration_s",
        (r"duration_s: 10\.015", 0),
        r"test #1: a 10\.015 s record at simulation\.sample_rate_hz 100 Hz holds 2 sample\(s\) from "
        r"the disturbance at 10 s on; expected at least 3 \(duration_s >= 10\.02 s\)$",
    ),
    BadPlan(
        "sinus_shorter_than_two_periods",
        in_test(3, "    duration_s: 210\n", "    duration_s: 40\n"),
        "tests[2].duration_s",
        (r"duration_s: 40$", 0),
        r"test #3: the sinus at 0\.05 Hz lasts 30 s in the record; expected at least 2 periods "
        r"\(40 s\)",
    ),
    # ------------------------------------------------ strict types
    BadPlan(
        "boolean_for_a_number",
        replace("  kp: 2.0\n", "  kp: true\n"),
        "governor.kp",
        (r"kp: true", 0),
        r"got true, a boolean, not a number; expected a number \(Proportional gain",
    ),
    BadPlan(
        "yes_for_a_number",  # YAML 1.1 reads yes as true
        replace("    start_s: 10\n", "    start_s: yes\n"),
        "tests[0].start_s",
        (r"start_s: yes", 0),
        r"got true, a boolean, not a number; expected a number",
    ),
    BadPlan(
        "text_for_a_boolean",
        replace("    pss: true\n", "    pss: 'yes'\n"),
        "tests[4].pss",
        (r"pss: 'yes'", 0),
        r"got 'yes'; expected true or false",
    ),
    BadPlan(
        "number_for_a_boolean",
        replace("    pss: true\n", "    pss: 1\n"),
        "tests[4].pss",
        (r"pss: 1", 0),
        r"got 1; expected true or false",
    ),
    BadPlan(
        "quoted_number",
        replace("  kp: 2.0\n", "  kp: '2.0'\n"),
        "governor.kp",
        (r"kp: '2.0'", 0),
        r"got '2\.0'; expected a valid number",
    ),
    BadPlan(
        "boolean_for_a_name",  # the Norway problem: YAML 1.1 reads NO as false
        replace("  unit: Unit 1\n", "  unit: NO\n"),
        "campaign.unit",
        (r"unit: NO", 0),
        r"got false, which YAML reads as a boolean .*; expected a text: quote it",
    ),
    BadPlan(
        "quoted_date",
        replace("start_date: 2027-03-08", "start_date: '2027-03-08'"),
        "campaign.start_date",
        (r"start_date: '2027-03-08'", 0),
        r"got '2027-03-08', a quoted text; expected a date, YYYY-MM-DD unquoted",
    ),
    BadPlan(
        "float_for_an_integer",
        replace("  - number: 2\n", "  - number: 2.5\n"),
        "tests[1].number",
        (r"number: 2\.5", 0),
        r"got 2\.5; expected a valid integer",
    ),
    # ------------------------------------------------ texts
    BadPlan(
        "control_character_in_a_title",
        replace("  title: Speed governor and turbine model validation tests\n",
                '  title: "Speed governor\\a tests"\n'),
        "campaign.title",
        (r"^  title: ", 0),
        r"got a text with a control character \(U\+0007\) at character 15; expected printable "
        r"text on one line",
    ),
    BadPlan(
        "nul_in_a_name",
        replace("  engineer: Commissioning engineer\n", '  engineer: "Commissioning\\0"\n'),
        "campaign.engineer",
        (r"^  engineer: ", 0),
        r"got a text with a control character \(U\+0000\) at character 14",
    ),
    BadPlan(  # on test #2: at line 100, rich printed test #1's 'file:100:' as an emoji
        "line_break_in_a_test_title",
        replace("    title: Frequency sweep 0.01-5 Hz, gate feedback\n",
                '    title: "Negative\\nstep"\n'),
        "tests[1].title",
        (r"title: \"Negative", 0),
        r"got a text with a line break \(U\+000A\) at character 9; expected printable text on "
        r"one line",
    ),
    BadPlan(
        "absurdly_long_title",
        replace("  plant: Example hydroelectric plant\n", "  plant: " + "x" * 100_000 + "\n"),
        "campaign.plant",
        (r"^  plant: x", 0),
        r"got a text of 100,000 characters; expected at most 200$",
    ),
    BadPlan(
        "disturbance_file_outside_the_plan_folder",
        replace("{kind: gate_ramp, rate_pu_per_s: 0.01, ramp_duration_s: 5}",
                "{kind: file, target: gate, path: ../../secret.csv, value_column: v}"),
        "tests[11].disturbance.path",
        (r"path: \.\./\.\./secret\.csv", 0),
        r"got '\.\./\.\./secret\.csv', which leaves the plan's folder; expected a file in the "
        r"plan's folder or below it",
    ),
    BadPlan(
        "playback_without_recording",
        replace("{kind: gate_ramp, rate_pu_per_s: 0.01, ramp_duration_s: 5}",
                "{kind: playback, target: gate}"),
        "tests[11].recording",
        (r"- number: 12$", 0),
        r"missing; a play-back is driven by the test's recording \(expected a recording that "
        r"maps gate\)$",
    ),
    BadPlan(
        "guess_of_an_unknown_key",
        replace("\ntests:\n", "\nguesses: [governor.kpp]\ntests:\n"),
        "guesses[0]",
        (r"^guesses:", 0),
        r"'governor\.kpp' is not a value of the plan's sections; expected section\.key, such "
        r"as governor\.kp or unit\.inertia_constant_s",
    ),
    BadPlan(
        "absolute_disturbance_file",
        replace("{kind: gate_ramp, rate_pu_per_s: 0.01, ramp_duration_s: 5}",
                "{kind: file, target: gate, path: /etc/passwd, value_column: v}"),
        "tests[11].disturbance.path",
        (r"path: /etc/passwd", 0),
        r"got the absolute path '/etc/passwd'; expected a file relative to the plan's folder",
    ),
    # ------------------------------------------------ size, shape and encoding
    BadPlan(  # MemoryError after 38 s
        "alias_bomb",
        lambda text: alias_bomb() + text,
        "a4[7]",
        (r"^a4:", 0),
        r"the aliases expand the plan to more than 100,000 values; expected at most 100,000 keys, "
        r"values and list items in all",
    ),
    BadPlan(
        "deep_nesting",
        replace("  rated_mva: 100\n", "  rated_mva: " + "[" * 100 + "]" * 100 + "\n"),
        "unit.rated_mva" + "[0]" * 30,
        (r"^  rated_mva: \[\[", 0),
        r"the plan nests more than 32 mappings and lists deep here; expected a plan's few levels",
    ),
    BadPlan(  # RecursionError in the Python parser; libyaml stops at 1000 levels
        "very_deep_nesting",
        replace("  rated_mva: 100\n", "  rated_mva: " + "[" * 50_000 + "]" * 50_000 + "\n"),
        None,
        (r"^  rated_mva: \[\[", 0),
        r"YAML syntax error: exceeded maximum nesting depth .*expected a plan's few levels of keys "
        r"and lists, at most 32\)$",
    ),
    BadPlan(  # the parser exhausted the memory
        "oversized_file",
        lambda text: text + ("# padding\n" * 500_000),
        None,
        None,
        r"the file is 5,0\d\d,\d\d\d bytes, more than the 4,000,000 bytes a plan may have; expected "
        r"a plan's YAML text",
    ),
    BadPlan(
        "binary_file",
        lambda text: b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(range(256)),
        None,
        3,
        r"cannot read the plan: byte 8 is NUL, so it is a binary file; expected a UTF-8 text file$",
    ),
    BadPlan(
        "utf16_file",
        lambda text: text.encode("utf-16"),
        None,
        1,
        r"cannot read the plan: it is UTF-16 or UTF-32 text .*; expected a UTF-8 text file$",
    ),
    BadPlan(
        "yaml_scalar",
        lambda text: "just some words\n",
        "(top level)",
        1,
        r"the file is a YAML string; expected a plan: a YAML mapping",
    ),
    BadPlan(
        "control_character_in_the_file",
        replace("  rated_mva: 100\n", "  rated_mva: 100\x07\n"),
        None,
        (r"rated_mva: 100", 0),
        r"YAML syntax error: the character U\+0007 at column 17 is not allowed in YAML",
    ),
    BadPlan(
        "derivative_on_outside_its_words_and_numbers",
        replace("  feedback: gate\n", "  feedback: gate\n  derivative_on: 1.5\n"),
        "governor.derivative_on",
        (r"derivative_on: 1.5", 0),
        r"got 1.5; expected 'error', 'frequency' or a number in \[0, 1\]",
    ),
    BadPlan(
        "tu_pelec_misspelt",
        replace("  damping_pu: 10.0\n", "  damping_pu: 10.0\n  tu_pelec: electric\n"),
        "grid.tu_pelec",
        (r"tu_pelec: electric", 0),
        r"got 'electric'; expected 'electrical' or 'mechanical'",
    ),
]
