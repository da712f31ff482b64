"""Company templates: a user folder in front of the defaults; template errors in one line."""

from __future__ import annotations

import pytest
from pypdf import PdfReader

from campaign.report import ReportError, render_report
from campaign.report.render import default_templates_dir, environment, search_path, stylesheets

INTRO = """<section class="chapter">
<h1 class="chapter" id="introduction">Introduction</h1>
<p>COMPANY-INTRO-MARKER for {{ campaign.plant }}</p>
</section>
"""


def pdf_text(path):
    return " ".join(" ".join((p.extract_text() or "").split()) for p in PdfReader(path).pages)


def test_a_user_chapter_and_stylesheet_replace_the_defaults(tiny_run, tmp_path):
    company = tmp_path / "company"
    (company / "chapters").mkdir(parents=True)
    (company / "chapters" / "introduction.html.j2").write_text(INTRO)
    css = (default_templates_dir() / "report.css").read_text()
    (company / "report.css").write_text(
        css + '\n@page { @bottom-left { content: "COMPANY-CSS-MARKER"; } }\n')
    out = render_report(tiny_run, templates_dir=company)
    text = pdf_text(out.pdf)
    assert "COMPANY-INTRO-MARKER for Example hydroelectric plant" in text
    assert text.count("COMPANY-CSS-MARKER") == out.pages
    # the standard introduction is gone, the other chapters are the defaults
    assert "Besides some specific tests" not in text
    assert "Speed governor and turbine models validation is achieved" in text
    assert "1 Introduction" in text and "2 Validating models" in text


def test_custom_css_is_added_after_the_default(tmp_path):
    (tmp_path / "custom.css").write_text("h1 { color: red; }")
    env = environment(search_path(tmp_path))
    sheets = stylesheets(env)
    assert len(sheets) == 2
    assert "@page" in sheets[0][0] and sheets[1][0] == "h1 { color: red; }"


@pytest.mark.parametrize("source, match", [
    ("<p>\n\n{% if %}\n</p>\n", r"conclusion.html.j2:3: template syntax error: "),
    ("<p>\n{{ nothing_here }}\n</p>\n",
     r"conclusion.html.j2:2: template error: 'nothing_here' is undefined"),
    ("{{ campaign.nope }}\n", r"conclusion.html.j2:1: template error: .*nope"),
])
def test_template_errors_are_one_line(tiny_run, tmp_path, source, match):
    company = tmp_path / "company"
    (company / "chapters").mkdir(parents=True)
    (company / "chapters" / "conclusion.html.j2").write_text(source)
    with pytest.raises(ReportError, match=match) as err:
        render_report(tiny_run, templates_dir=company)
    assert "\n" not in str(err.value)
    assert not (tiny_run / "report.pdf").exists()


def test_bad_templates_folder(tiny_run, tmp_path):
    with pytest.raises(ReportError, match="no such folder"):
        render_report(tiny_run, templates_dir=tmp_path / "missing")
    f = tmp_path / "file.css"
    f.write_text("")
    with pytest.raises(ReportError, match="not a folder"):
        render_report(tiny_run, templates_dir=f)


def test_the_default_templates_are_there():
    d = default_templates_dir()
    for name in ("report.html.j2", "macros.html.j2", "report.css", "planning.html.j2",
                 "planning.css", "chapters/test.html.j2", "chapters/validation.html.j2"):
        assert (d / name).is_file(), name
