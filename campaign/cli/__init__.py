"""The ``campaign`` command line: each command parses, calls one library function, renders.

What a user sees follows four rules:

* ``--json`` prints the command's result as JSON on stdout, and nothing else there.
* Text that comes from the user or from files (titles, names, paths, messages) is never read
  as console markup: it is put in rich ``Text`` objects, never in markup strings.
* Tables choose their columns for the terminal's width: identifiers and numbers never wrap,
  titles wrap at spaces, and the least useful columns go first when the terminal is narrow.
* A command ends in one of five ways: its result (exit 0); one line ``error: ...`` for bad
  input, a library error (exit 2); one line for an internal error, a bug, with the file its
  traceback was written to (exit 1); ``interrupted`` after Ctrl-C (130); ``terminated``
  after SIGTERM (143), the partial run folders cleaned up as after Ctrl-C. Usage errors are
  typer's (exit 2).

Progress goes to stderr, and only when stderr is a terminal: the library's callback
(:mod:`campaign.progress`) drawn as one line with the stage, a bar, ``k/N`` and the time since
the command started.

The command line is this package: :mod:`.core` (the typer application), one module per command
(:mod:`.plan`, :mod:`.run`, :mod:`.validate`, :mod:`.report`, :mod:`.demo`), and what they
share: :mod:`.output` (consoles, tables), :mod:`.progress` (the progress line) and
:mod:`.outcome` (how a command ends). Every name is importable from here; a test that
replaces one (``example_plan``, ``err_console``) replaces it in the module that uses it.
"""

from __future__ import annotations

from .core import _Command, app
from .demo import demo_cmd, demo_json, example_plan
from .export import export_cmd, render_export
from .outcome import traceback_file
from .output import Col, console, err_console, fit_table, percent
from .plan import (
    DISTURBANCE_LABELS,
    PREPARATION_ROWS,
    amplitude_text,
    plan_cmd,
    plan_summary,
    render_plan,
)
from .progress import ProgressLine
from .report import render_report_lines, report_cmd
from .run import VERDICT_STYLE, Source, render_run, run_cmd, run_json
from .validate import render_validation, validate_cmd

# the commands, in the order `campaign --help` lists them
app.command("plan", cls=_Command)(plan_cmd)
app.command("run", cls=_Command)(run_cmd)
app.command("validate", cls=_Command)(validate_cmd)
app.command("report", cls=_Command)(report_cmd)
app.command("export", cls=_Command)(export_cmd)
app.command("demo", cls=_Command)(demo_cmd)

__all__ = [
    "app",
    "console",
    "err_console",
    "Source",
    "traceback_file",
    "ProgressLine",
    "Col",
    "fit_table",
    "percent",
    "DISTURBANCE_LABELS",
    "amplitude_text",
    "plan_summary",
    "PREPARATION_ROWS",
    "render_plan",
    "plan_cmd",
    "VERDICT_STYLE",
    "run_json",
    "render_run",
    "run_cmd",
    "render_validation",
    "validate_cmd",
    "render_report_lines",
    "report_cmd",
    "render_export",
    "export_cmd",
    "example_plan",
    "demo_json",
    "demo_cmd",
    "main",
]


def main() -> None:  # pragma: no cover
    app()
