"""The engineer's discussion: a Markdown file in the run folder, written once as a stub and
read back on every render.

``RUN_DIR/discussion.md`` has one ``## Test #N: title`` section per test, then
``## Recommendations`` and ``## Conclusion``. The stub carries the methodology's prompts for
each kind of test and the observations the analysis made by itself; the engineer replaces
them with the discussion. The text before the first ``##`` heading is for the reader of the
file only.

The Markdown is rendered safely: raw HTML is escaped (shown as text), links are shown as their
text and address, images as a text mention: nothing is ever fetched.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from markupsafe import Markup, escape

from .errors import ReportError

FILENAME = "discussion.md"

PROMPTS = {
    "frequency_step": (
        "Describe the behaviours of the PID output, the gate servomotor and the power, "
        "identifying the effect of the proportional, integral and derivative gains. Qualify and "
        "quantify the servomotor and power behaviours. Compare with the anticipated results "
        "according to the controller gains, and the servomotor and power models based on the "
        "available data and/or classical modelling. Observe the water hammer effect on the "
        "power curve."
    ),
    "frequency_ramp": (
        "Describe the behaviours of the PID output, the gate servomotor and the power during and "
        "after the ramp. Compare the final gate and power changes with the permanent droop, and "
        "the rates with the controller gains and the servomotor's rate limits. Observe the "
        "water hammer effect on the power curve."
    ),
    "gate_ramp": (
        "The gate-control ramp moves the gate and the power without the correction of the "
        "feedback. Determine the delay between the gate movement and the power variation and "
        "describe the water hammer; compare with the water starting time of the model."
    ),
    "frequency_sweep": (
        "Describe the actual results. Note the inversions of phase polarities if there are. "
        "Compare actual and anticipated results. Try to explain the differences. Focus on "
        "possible dead times and distortions, and on the resonance of the electric power."
    ),
    "sinus": (
        "Quantify the gate and the power in terms of gain and phase lag at the oscillation "
        "frequency. Compare the PID output response to what you anticipated from the PID "
        "controller gains and time constants. Compare the measured electric power with the "
        "mechanical power estimated from the polynomial (filtered signals) and observe the "
        "water hammer effect."
    ),
    "load_step": (
        "Describe the island frequency behaviour, the gate servomotor behaviour and the power: "
        "compare the actual power with its estimate from the polynomial (the quick power "
        "decrease following the gate opening and the subsequent delay). Does the steady-state "
        "frequency deviation coincide with the permanent droop setting? Compare the test with "
        "the off-line simulations with the assumed and the classical models; adjust the model "
        "where they differ."
    ),
    "load_step_pss": (
        "Compare this test with its equivalent without PSS emulation: the simulated electric "
        "power and the frequency deviation. Did the PSS reduce the frequency dip and improve the "
        "damping? Note that a PSS does not always improve the frequency stability."
    ),
    "file": (
        "Describe the behaviours of the PID output, the gate servomotor and the power. Compare "
        "actual and anticipated results and try to explain the differences."
    ),
}
"""The methodology's prompts for the discussion of each kind of test."""

RECOMMENDATIONS_STUB = (
    "campaign drafts the recommendations from the results while this section holds only this "
    "paragraph: the draft is in the report and in drafts.md, rewritten on each render. Replace "
    "this paragraph with your recommendations (start from drafts.md).\n")
CONCLUSION_STUB = (
    "campaign drafts the conclusion from the results while this section holds only this "
    "paragraph (see drafts.md). Replace it with your conclusion.\n")
DRAFT_STUBS = {
    "recommendations": (RECOMMENDATIONS_STUB,
                        "### Speed governor model and settings\n\nWrite your recommendations."
                        "\n\n### Turbine model\n\nWrite your recommendations.\n"),
    "conclusion": (CONCLUSION_STUB, "Write your conclusion.\n"),
}
"""The texts of a closing section that leave it to campaign's draft: today's stub and the
earlier one (of run folders made before the drafts)."""


def is_stub(section: str, text: str) -> bool:
    """Whether the discussion's ``section`` (``recommendations`` or ``conclusion``) is still
    its stub or empty: the report then shows campaign's draft."""
    mine = " ".join(text.split())
    return not mine or any(mine == " ".join(s.split()) for s in DRAFT_STUBS[section])


_HEADING = re.compile(r"^##(?!#)\s*(.*?)\s*#*\s*$")
_TEST = re.compile(r"^test\s*#\s*(\d+)\b\s*(?::\s*(.*))?$", re.IGNORECASE)
_FENCE = re.compile(r"^\s{0,3}(```|~~~)")


@dataclass
class Discussion:
    """The discussion file parsed: Markdown text by section."""

    path: Path
    tests: dict[int, str] = field(default_factory=dict)
    recommendations: str = ""
    conclusion: str = ""


def prompt_for(test) -> str:
    """The methodology's prompt for a test of this kind."""
    kind = test.disturbance.kind
    if kind == "load_step" and test.pss:
        return PROMPTS["load_step_pss"]
    return PROMPTS.get(kind, PROMPTS["file"])


def stub_text(plan, tests, observations: dict[int, list[str]], source: str) -> str:
    """The discussion file's first content: prompts and the analysis' observations."""
    c = plan.campaign
    lines = [
        f"# Discussion: {c.title}",
        "",
        f"{c.plant}, {c.unit}. Run from the {'bench recordings' if source == 'bench' else 'simulator'}.",
        "",
        "Write the discussion under each heading below: `campaign report` puts this text in the",
        "report each time it renders. Keep the `## ` headings (one per test, then Recommendations",
        "and Conclusion). This is Markdown (*emphasis*, lists, tables); raw HTML is shown as text",
        "and images are not loaded. This file is written once and never overwritten.",
        "",
    ]
    for t in tests:
        lines += [f"## Test #{t.number}: {t.title}", "", prompt_for(t), ""]
        notes = observations.get(t.number) or []
        if notes:
            lines += ["Observations of the analysis:", ""]
            lines += [f"- {n}" for n in notes]
            lines.append("")
    lines += ["## Recommendations", "", RECOMMENDATIONS_STUB, "## Conclusion", "",
              CONCLUSION_STUB]
    return "\n".join(lines)


def ensure_discussion(run_dir: Path, plan, tests, observations, source) -> tuple[Path, bool]:
    """Write the stub if the run has no discussion file yet; never overwrite one.

    Returns
    -------
    (Path, bool)
        The file and whether it was written now.
    """
    path = Path(run_dir) / FILENAME
    if path.exists():
        return path, False
    text = stub_text(plan, tests, observations, source)
    tmp = path.with_name(f".{FILENAME}.{os.getpid()}.tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        try:
            os.link(tmp, path)  # fails if the file appeared meanwhile: never overwrite
        except FileExistsError:
            return path, False
        finally:
            tmp.unlink(missing_ok=True)
    except OSError as exc:
        raise ReportError(f"{path}: cannot write the discussion file ({exc.strerror})") from None
    return path, True


def parse_discussion(path: Path, test_numbers) -> Discussion:
    """Read the discussion file back.

    Raises
    ------
    ReportError
        On a heading that is neither ``Test #N``, ``Recommendations`` nor ``Conclusion``, a
        test that is not in the run, a section given twice, or a file that is not UTF-8 text.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ReportError(f"{path}: not UTF-8 text (byte {exc.start}); expected a Markdown "
                          "file") from None
    except OSError as exc:
        raise ReportError(f"{path}: cannot read the discussion file ({exc.strerror})") from None
    known = set(test_numbers)
    out = Discussion(path)
    sections: dict = {}
    current, buf, in_fence = None, [], False

    def close():
        if current is not None:
            sections[current] = "\n".join(buf).strip() + "\n"

    for no, line in enumerate(text.splitlines(), start=1):
        if _FENCE.match(line):
            in_fence = not in_fence
        m = None if in_fence else _HEADING.match(line)
        if m is None:
            buf.append(line)
            continue
        title = m.group(1)
        tm = _TEST.match(title)
        if tm:
            key = int(tm.group(1))
            if key not in known:
                raise ReportError(
                    f"{path}:{no}: '## {title}': no test #{key} in the run (tests: "
                    f"{', '.join(f'#{n}' for n in sorted(known))})")
        elif title.lower() in ("recommendations", "recommendation"):
            key = "recommendations"
        elif title.lower() in ("conclusion", "conclusions"):
            key = "conclusion"
        else:
            raise ReportError(
                f"{path}:{no}: unknown section '## {title}'; expected '## Test #N: title', "
                "'## Recommendations' or '## Conclusion'")
        if key in sections or key == current:
            raise ReportError(f"{path}:{no}: '## {title}' is given twice; expected each section "
                              "once")
        close()
        current, buf = key, []
    close()
    out.tests = {k: v for k, v in sections.items() if isinstance(k, int)}
    out.recommendations = sections.get("recommendations", "")
    out.conclusion = sections.get("conclusion", "")
    return out


# ------------------------------------------------------------------ Markdown, safely

_HEADING_TAG = {1: "h3", 2: "h4", 3: "h4", 4: "h5", 5: "h6", 6: "h6"}


def _markdown():
    from markdown_it import MarkdownIt

    md = MarkdownIt("commonmark", {"html": False, "linkify": False, "typographer": False})
    md.enable(["table", "strikethrough"])

    def image(self, tokens, idx, options, env):
        tok = tokens[idx]
        alt = "".join(c.content for c in (tok.children or [])) or tok.content
        src = tok.attrGet("src") or ""
        return (f'<span class="md-image">[image not shown: {escape(alt)}'
                f'{" – " + escape(src) if src else ""}]</span>')

    def link_open(self, tokens, idx, options, env):
        env.setdefault("links", []).append(tokens[idx].attrGet("href") or "")
        return '<span class="md-link">'

    def link_close(self, tokens, idx, options, env):
        href = env["links"].pop() if env.get("links") else ""
        return f'</span> <span class="md-url">({escape(href)})</span>' if href else "</span>"

    def heading_open(self, tokens, idx, options, env):
        level = int(tokens[idx].tag[1])
        return f'<{_HEADING_TAG[level]} class="md">'

    def heading_close(self, tokens, idx, options, env):
        level = int(tokens[idx].tag[1])
        return f"</{_HEADING_TAG[level]}>\n"

    md.add_render_rule("image", image)
    md.add_render_rule("link_open", link_open)
    md.add_render_rule("link_close", link_close)
    md.add_render_rule("heading_open", heading_open)
    md.add_render_rule("heading_close", heading_close)
    return md


_MD = None


def render_markdown(text: str) -> Markup:
    """Markdown to safe HTML: raw HTML escaped, links as text, images as a text mention."""
    global _MD
    if _MD is None:
        _MD = _markdown()
    return Markup(_MD.render(text or "", {}))
