"""``campaign report``: a run rendered into its PDF report."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.console import Console
from rich.text import Text

from .outcome import _outcome
from .output import _bullets, _emit_json, _plural, _print, _report_json, console
from .progress import ProgressLine


def render_report_lines(result, out: Console) -> None:
    _print(out, "Report: ", (str(result.pdf), "bold"),
           f" ({_plural(result.pages, 'page')}, {_plural(result.figures, 'figure')}, "
           f"{result.seconds:.1f} s)")
    _print(out, "Discussion: ", str(result.discussion), " (edit it and render again)")
    if getattr(result, "figures_folder", None):
        _print(out, "Figures: ", str(result.figures_folder), " (each as SVG, PNG and the CSV "
               "of its curves)")
    if result.html:
        _print(out, "HTML: ", str(result.html))
    _bullets(out, Text("warning:", style="yellow"), list(result.warnings))


def report_cmd(
    run_dir: Path = typer.Argument(..., metavar="RUN_DIR", help="A run folder (campaign run)."),
    out: Path | None = typer.Option(None, metavar="PDF", help="The PDF to write "
                                    "(RUN_DIR/report.pdf if absent)."),
    templates: Path | None = typer.Option(None, metavar="DIR", help="A folder of templates "
                                          "and stylesheets in front of the defaults."),
    html: bool = typer.Option(False, "--html", help="Keep the intermediate HTML beside the PDF."),
    force: bool = typer.Option(False, "--force", help="Replace an existing PDF, HTML or figure "
                               "folder that is not this run's own unchanged report."),
    as_json: bool = typer.Option(False, "--json", help="Print what was written as JSON."),
):
    """Render a run into its PDF report (and write the discussion file once)."""
    with _outcome():
        with ProgressLine() as bar:
            from ..report import render_report

            result = render_report(run_dir, out_pdf=out, templates_dir=templates,
                                   keep_html=html, progress=bar, force=force)
        if as_json:
            _emit_json(_report_json(result))
        else:
            render_report_lines(result, console)
