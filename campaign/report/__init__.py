"""The report: a run folder into a PDF, and the daily planning of a plan.

Rendered in steps: the context from the run's results (:mod:`.context`, built chapter by
chapter in :mod:`.chapters`), the figures of its figure list (:mod:`.figures`,
:mod:`.comparison_plots`, :mod:`.characteristic_plots`, :mod:`.diagrams`, one house style in
:mod:`.style`; their files written by :mod:`.figure_files`), the HTML from jinja2 templates
(``campaign.templates``, or a user's folder in front of them; its contents read by
:mod:`.contents`), the PDF through weasyprint (:mod:`.render`). The engineer's discussion
lives in the run folder (:mod:`.discussion`). The daily planning is :mod:`.planning`, with
its order rules in :mod:`.planning_order` and its stroke check in :mod:`.strokes`.
"""

from .errors import ReportError
from .formatting import fmt_value
from .render import ReportOutput, render_report

__all__ = ["ReportError", "ReportOutput", "fmt_value", "render_planning", "render_report",
           "run_demo"]


def render_planning(plan_path, out_pdf, templates_dir=None, keep_html=False):
    """The daily planning printout of a plan (see :func:`campaign.report.planning.render_planning`)."""
    from .planning import render_planning as _render

    return _render(plan_path, out_pdf, templates_dir=templates_dir, keep_html=keep_html)


def run_demo(out_dir=None, progress=None):
    """Run the example plan and render its reports (see :func:`campaign.report.demo.run_demo`)."""
    from .demo import run_demo as _run

    return _run(out_dir, progress=progress)
