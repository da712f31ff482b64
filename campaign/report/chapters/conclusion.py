"""The recommendations and the conclusion: drafted by ``campaign`` from the results, until the
engineer writes them in the run's discussion file.

The drafts say only what the run shows:

- every anticipated result of the run with its verdict (a table, always shown);
- the governor settings the results support: the settings the tests ran with, kept when the
  closed-loop tests were stable and their anticipated results passed, to review otherwise
  (each failed result named);
- the model to hand over: the plan's model (adequate), the plan's model extended with the
  causes found (with their fitted values), or none (unexplained; without a validation, none
  yet), and its parameters;
- the parameters no test identified, each with the test that would identify it (the
  validation's warnings);
- the tests of the plan not run.

A section of ``discussion.md`` that still holds its stub (:data:`~..discussion.DRAFT_STUBS`)
is the draft's; anything else the engineer wrote there replaces the draft. The drafts' Markdown
is written beside the report (``drafts.md``) on each render, to copy into the discussion file
and edit.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass

from ..discussion import Discussion, is_stub, render_markdown
from ..formatting import fmt_value
from .tests import expectation_rows

DRAFTS_FILE = "drafts.md"
"""The drafts' Markdown, beside the report (rewritten on each render)."""

NOTICE = ("Draft written by campaign from the results; the engineer replaces it in {file} "
          "(its Markdown is in {drafts}).")

CALIBRATION_SHIFT = 0.02
"""A calibrated parameter worth a recommendation moves from the plan's value by more than this
share of it, and by more than three of its standard deviations."""

_IDENTIFY = re.compile(r"^(?P<param>[\w.]+): the tests used \((?P<tests>[^)]*)\) do not "
                       r"identify it; (?P<would>.*) would identify it$")


@dataclass
class Drafts:
    """The drafted sections, as Markdown."""

    recommendations: str
    conclusion: str

    def markdown(self) -> str:
        """The text of ``drafts.md``: both sections under the discussion file's headings."""
        return ("# Drafts of the report's closing chapters\n\n"
                "campaign rewrites this file on each render. Copy a section into "
                "discussion.md, in place of its stub, and edit it there.\n\n"
                f"## Recommendations\n\n{self.recommendations}\n"
                f"## Conclusion\n\n{self.conclusion}")


def closing_chapters(run, discussion: Discussion, validation=None) -> dict:
    """The closing chapters (``discussion`` in the templates): the summary of every anticipated
    result and, for the recommendations and the conclusion, the engineer's text or the draft
    (``*_draft`` tells which); ``drafts`` holds the drafts' Markdown for ``drafts.md``.

    ``validation`` is the run's typed validation (:class:`~campaign.validation.records.
    Validation`), None when the run has none.
    """
    summary = anticipated_summary(run)
    drafts = draft_sections(run, summary, validation)
    out = {"summary": summary, "counts": verdict_counts(summary),
           "file": discussion.path.name, "drafts_file": DRAFTS_FILE, "drafts": drafts,
           "notice": NOTICE.format(file=discussion.path.name, drafts=DRAFTS_FILE)}
    for key in ("recommendations", "conclusion"):
        own = getattr(discussion, key)
        draft = is_stub(key, own)
        out[key] = render_markdown(getattr(drafts, key) if draft else own)
        out[f"{key}_draft"] = draft
    return out


def anticipated_summary(run) -> list[dict]:
    """Every anticipated result of the run, test by test: the test's rows of the tests
    chapter (:func:`~.tests.expectation_rows`) with its number."""
    rows = []
    for n in run.test_numbers:
        for row in expectation_rows(run.analysis(n)):
            rows.append({"test": n, **row})
    return rows


def verdict_counts(summary) -> dict:
    """How many anticipated results have each verdict, most frequent first."""
    return dict(Counter(r["verdict"] for r in summary).most_common())


def draft_sections(run, summary, validation=None) -> Drafts:
    """The drafted recommendations and conclusion, as Markdown."""
    plan = run.plan
    settings = settings_text(plan)
    failed = [r for r in summary if r["verdict"] == "fail"]
    closed = [n for n in run.test_numbers if plan.test(n).mode == "closed_loop"]
    unstable = [n for n in closed if run.analysis(n).figures.stable is False]
    rec = ["### Speed governor settings", ""]
    if not closed:
        rec.append(f"The tests ran with {settings}. No closed-loop test was run: the settings' "
                   "stability in an island is not shown by this run.")
    elif unstable or failed:
        rec.append(f"The tests ran with {settings}. Review these settings before keeping them:")
        rec.append("")
        rec += [f"- Test #{n} was not stable." for n in unstable]
        rec += [f"- Test #{r['test']}: {_what(r)}: {r['actual']} {r['unit']} against "
                f"{r['expected']} ({r['verdict']})." for r in failed]
    else:
        rec.append(f"The results support keeping the settings the tests ran with: {settings}. "
                   f"{_closed_loop_evidence(run, closed)}")
    rec += ["", "### Model to hand over", ""]
    rec += model_paragraphs(run, validation)
    unidentified = unidentified_parameters(validation)
    if unidentified:
        rec += ["", "### Parameters no test identified", ""]
        rec += [f"- `{p}`: not identified by Tests {tests}; {would} would identify it."
                for p, tests, would in unidentified]
    missing = [t.number for t in plan.tests if t.number not in set(run.test_numbers)]
    if missing:
        rec += ["", "### Tests still to run", "",
                f"Tests {_numbers(missing)} of the plan are not in this run."]
    return Drafts("\n".join(rec) + "\n", conclusion_text(run, summary, validation, missing))


def settings_text(plan) -> str:
    """The governor settings of the plan in one phrase, with their units."""
    g, s = plan.governor, plan.servo
    feedback = {"gate": "gate", "pid_output": "PID output", "power": "power"}[g.feedback]
    return (f"Kp = {fmt_value(g.kp)}, Ki = {fmt_value(g.ki_per_s)} 1/s, "
            f"Kd = {fmt_value(g.kd_s)} s (filter {fmt_value(g.derivative_filter_s)} s), "
            f"permanent droop {fmt_value(100 * g.permanent_droop_pu)} % on the {feedback} "
            f"feedback, gate rates {fmt_value(s.opening_rate_pu_per_s)} pu/s opening and "
            f"{fmt_value(s.closing_rate_pu_per_s)} pu/s closing")


def _closed_loop_evidence(run, closed) -> str:
    """What the closed-loop tests showed: stable, their lowest frequency and measured droop."""
    f_hz = run.plan.unit.rated_frequency_hz
    parts = []
    for n in closed:
        figs = run.analysis(n).figures
        bits = []
        if figs.freq_min_pu is not None:
            bits.append(f"lowest frequency deviation {fmt_value(f_hz * figs.freq_min_pu, 3)} Hz")
        if figs.droop is not None:
            bits.append(f"measured droop {fmt_value(100 * figs.droop.measured_droop_pu, 3)} % "
                        f"for a {fmt_value(100 * figs.droop.setting_pu, 3)} % setting")
        parts.append(f"Test #{n}" + (f" ({', '.join(bits)})" if bits else ""))
    return (f"The island tests were stable: {'; '.join(parts)}, and every anticipated result "
            "judged on them passed.")


def model_paragraphs(run, validation) -> list[str]:
    """The model the results support, and its parameters (Markdown lines)."""
    if validation is None:
        if run.source == "sim":
            return ["This run simulates the plan's model: it validates nothing. Run the tests "
                    "on the bench, then `campaign validate` on the bench run, before "
                    "recommending a model."]
        return ["The bench run is not validated yet: `campaign validate` on it compares each "
                "test with the plan's model and names what the model gets wrong."]
    judged = [j for sigs in validation.judgement.values() for j in sigs.values()]
    within = sum(j.baseline.within for j in judged)
    tests = _numbers(validation.tests)
    lines = []
    if validation.verdict == "adequate":
        lines.append(f"Hand over the plan's model: it reproduces Tests {tests} within the "
                     f"plan's tolerance ({within} of {len(judged)} test signals), and no "
                     "hypothesis of the validation explains a difference beyond the noise.")
    elif validation.verdict == "extended":
        ext = sum(j.extended.within for j in judged)
        causes = "; ".join(f"{c.name} ({_params(c.parameters, c.uncertainty)})"
                           for c in validation.causes)
        lines.append(f"Hand over the plan's model extended with {causes}: it reproduces "
                     f"{ext} of {len(judged)} test signals of Tests {tests} within the plan's "
                     f"tolerance, against {within} for the plan's model.")
    else:
        worst = "; ".join(f"Test #{r.test} {r.signal} ({', '.join(r.failed)})"
                          for r in validation.remainder[:4])
        lines.append("No model can be handed over yet: the plan's model misses the tests "
                     f"beyond the tolerance ({worst}) and no hypothesis of the validation "
                     "explains it. Review the plan's data for these tests before extending the "
                     "model by hand.")
    cal = validation.calibration
    if cal is not None and cal.fitted:
        rows = ["", "| Parameter | Plan | Fitted on the tests | Standard deviation |",
                "| --- | --- | --- | --- |"]
        rows += [f"| `{k}` | {fmt_value(cal.plan.get(k))} | {fmt_value(v)} | "
                 f"{fmt_value(cal.uncertainty.get(k))} |" for k, v in cal.fitted.items()]
        shifted = calibration_shifts(cal)
        lines += rows
        lines.append("")
        if shifted:
            lines.append("The calibration moves " + ", ".join(
                f"`{k}` from {fmt_value(a)} to {fmt_value(b)}" for k, a, b in shifted)
                + ": use the fitted values in the model handed over.")
        else:
            lines.append(f"The calibration moves no parameter by more than "
                         f"{fmt_value(100 * CALIBRATION_SHIFT)} % and three standard "
                         "deviations: the tests do not contradict the plan's values.")
    if cal is not None and cal.guesses:
        known, unknown = [], []
        for key, name in cal.guesses.items():
            sd = cal.uncertainty.get(name) if name else None
            value = cal.fitted.get(name) if name else None
            if sd is not None and value is not None and sd == sd and \
                    sd < 0.5 * max(abs(value), 1e-12):
                known.append(f"`{key}` ({fmt_value(value)} +/- {fmt_value(sd)})")
            else:
                unknown.append(f"`{key}`")
        if known:
            lines.append("Of the plan's guesses the tests identify " + ", ".join(known) + ".")
        if unknown:
            lines.append("The tests do not identify " + ", ".join(unknown) + ": these stay "
                         "guesses, not the unit's data; a test that would identify each is in "
                         "the validation's warnings.")
    return lines


def calibration_shifts(cal) -> list[tuple[str, float, float]]:
    """The calibrated parameters that moved (see :data:`CALIBRATION_SHIFT`): (name, plan,
    fitted)."""
    out = []
    for k, v in cal.fitted.items():
        p, sd = cal.plan.get(k), cal.uncertainty.get(k)
        if p is None or v is None:
            continue
        moved = abs(v - p)
        if moved > CALIBRATION_SHIFT * max(abs(p), 1e-12) and (sd is None or moved > 3 * sd):
            out.append((k, p, v))
    return out


def unidentified_parameters(validation) -> list[tuple[str, str, str]]:
    """The parameters the validation's tests do not identify: (parameter, tests, the test that
    would identify it), from its warnings."""
    if validation is None:
        return []
    out = []
    for w in validation.warnings:
        m = _IDENTIFY.match(w)
        if m:
            tests = [int(t) for t in re.findall(r"#(\d+)", m["tests"])]
            out.append((m["param"], _numbers(tests) if tests else m["tests"], m["would"]))
    return out


def conclusion_text(run, summary, validation, missing) -> str:
    """The drafted conclusion (Markdown)."""
    plan = run.plan
    where = "the bench recordings" if run.source == "bench" else "the simulator (the plan's model)"
    counts = verdict_counts(summary)
    judged = ", ".join(f"{k} {v}" for k, v in counts.items()) or "none"
    text = [f"Tests {_numbers(run.test_numbers)} of {plan.campaign.unit} at "
            f"{plan.campaign.plant} were analysed from {where}. Of the {len(summary)} "
            f"anticipated results, the verdicts are: {judged}."]
    if validation is not None:
        text.append({"adequate": "The plan's model is adequate for these tests.",
                     "extended": "The plan's model was extended with "
                                 + ", ".join(c.name for c in validation.causes)
                                 + ", which the tests identify.",
                     "unexplained": "The differences between the tests and the plan's model "
                                    "are not explained yet."}.get(validation.verdict, ""))
    closed = [n for n in run.test_numbers if plan.test(n).mode == "closed_loop"]
    if closed:
        failed = any(r["verdict"] == "fail" for r in summary)
        unstable = any(run.analysis(n).figures.stable is False for n in closed)
        text.append("The governor settings of the tests are to be reviewed (see the "
                    "recommendations)." if failed or unstable else
                    f"The island tests ({_numbers(closed)}) were stable with the governor "
                    "settings of the tests, which the results support.")
    if missing:
        text.append(f"Tests {_numbers(missing)} of the plan remain to be run.")
    return " ".join(t for t in text if t) + "\n"


def _what(row) -> str:
    return row["text"].rstrip(".") or row["check"]


def _params(values: dict, sd: dict) -> str:
    return ", ".join(f"{k} = {fmt_value(v)}" + (f" ± {fmt_value(sd[k], 2)}" if sd.get(k) else "")
                     for k, v in values.items())


def _numbers(numbers) -> str:
    """Test numbers as the report writes them: ``#1-#6``, ``#1, #4``."""
    numbers = sorted(numbers)
    if len(numbers) > 2 and numbers == list(range(numbers[0], numbers[-1] + 1)):
        return f"#{numbers[0]}-#{numbers[-1]}"
    return ", ".join(f"#{n}" for n in numbers)
