"""The engineer's discussion: written once, parsed back, rendered safely."""

from __future__ import annotations

import re

import pytest
from pypdf import PdfReader

from campaign.report import ReportError, render_report
from campaign.report import render as render_module
from campaign.report.discussion import parse_discussion, render_markdown

EVIL = """# my notes (ignored)

## Test #1: Negative frequency step

ENGINEER-TEXT-1 the gate opened fast.

<script>alert(1)</script>

![x](http://example.com/a.png) and [a link](https://example.com/page)

## Test #12: Opening gate-control ramp

ENGINEER-TEXT-12

## Recommendations

### Speed governor model and settings

Keep **Kp = 2**.

## Conclusion

ENGINEER-CONCLUSION
"""


def pdf_text(path):
    return " ".join(" ".join((p.extract_text() or "").split()) for p in PdfReader(path).pages)


def test_markdown_is_rendered_without_html_images_or_links():
    html = str(render_markdown("<script>alert(1)</script>\n\n![x](http://e.com/a.png) "
                               "[t](https://e.com) <img src=http://e.com/b.png>"))
    assert "<script" not in html and "&lt;script&gt;" in html
    assert "<img" not in html and "&lt;img" in html
    assert "<a " not in html and 'href' not in html
    assert "[image not shown: x – http://e.com/a.png]" in html


def test_stub_written_once_then_the_engineer_text_rendered_safely(tiny_run, monkeypatch):
    asked = []

    class Spy(render_module.LocalFetcher):
        def fetch(self, url, headers=None):
            asked.append(url)
            return super().fetch(url, headers)

    monkeypatch.setattr(render_module, "LocalFetcher", Spy)
    out = render_report(tiny_run)
    stub = out.discussion.read_text()
    assert "## Test #1:" in stub and "## Test #12:" in stub
    text = pdf_text(out.pdf)
    # the stub's closing sections leave the chapters to campaign's drafts, marked as such
    assert "Write your" not in text
    assert "Recommendations (draft)" in text and "Draft written by campaign" in text
    drafts = (tiny_run / "drafts.md").read_text()
    assert "## Recommendations" in drafts and "## Conclusion" in drafts
    assert "This run simulates the plan's model" in drafts
    # the tiny run's plan has no grid section: the model's defaults are flagged
    assert re.search(r"⚑ Grid reactance and damping \(power oscillation\) default used",
                     pdf_text(out.pdf))

    # the engineer edits it; the next render uses the text and never overwrites the file
    out.discussion.write_text(EVIL)
    before = out.discussion.read_bytes()
    asked.clear()
    again = render_report(tiny_run, keep_html=True)
    assert again.discussion.read_bytes() == before
    text = pdf_text(again.pdf)
    for marker in ("ENGINEER-TEXT-1", "ENGINEER-TEXT-12", "ENGINEER-CONCLUSION", "Keep Kp = 2"):
        assert marker in text
    assert "Draft written by campaign" not in text and "Recommendations (draft)" not in text
    assert "<script>alert(1)</script>" in text
    assert "[image not shown: x – http://example.com/a.png]" in text
    assert "a link (https://example.com/page)" in text
    assert asked and all(u.startswith("file:") for u in asked)
    assert not any("example.com" in u for u in asked)
    html = again.html.read_text()
    assert "<script>" not in html
    assert not re.search(r'<img[^>]+example\.com', html)


@pytest.mark.parametrize("text, match", [
    ("## Test #1: a\n\nx\n\n## Foo\n", r"discussion.md:5: unknown section '## Foo'"),
    ("## Test #99: a\n", r"discussion.md:1: '## Test #99: a': no test #99 in the run"),
    ("## Conclusion\n\na\n\n## Conclusion\n", r"discussion.md:5: '## Conclusion' is given twice"),
])
def test_malformed_discussion(tmp_path, text, match):
    path = tmp_path / "discussion.md"
    path.write_text(text)
    with pytest.raises(ReportError, match=match):
        parse_discussion(path, [1, 12])


def test_headings_in_code_blocks_are_text(tmp_path):
    path = tmp_path / "discussion.md"
    path.write_text("## Test #1: a\n\n```\n## not a heading\n```\n\n## Conclusion\n\nok\n")
    d = parse_discussion(path, [1])
    assert "## not a heading" in d.tests[1]
    assert d.conclusion.strip() == "ok"


def test_not_utf8(tmp_path):
    path = tmp_path / "discussion.md"
    path.write_bytes(b"## Test #1: a\n\xff\xfe")
    with pytest.raises(ReportError, match="not UTF-8"):
        parse_discussion(path, [1])
