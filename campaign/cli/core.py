"""The typer application: its group and commands with readable help, ``--version``, and
the option several commands parse alike (``--tests``)."""

from __future__ import annotations

import typer
from typer.core import TyperArgument, TyperCommand, TyperGroup, TyperOption

from .. import __version__
from ..errors import CampaignError


class _ReadableHelp:
    """``--help`` that reads like a command's: ``Usage: campaign run [OPTIONS] PLAN`` rather
    than ``{plan}``, and flags shown as flags, without a ``<bool>`` value."""

    def collect_usage_pieces(self, ctx):
        # {plan} -> PLAN's metavar as typed; {RUN_DIR}... (several) -> RUN_DIR...
        return [p[1:p.index("}")] + p[p.index("}") + 1:] if p.startswith("{") and "}" in p
                else p for p in super().collect_usage_pieces(ctx)]

    def get_params(self, ctx):
        params = super().get_params(ctx)
        for p in params:
            if isinstance(p, TyperOption) and p.is_flag and p.metavar is None:
                p.metavar = ""
            if isinstance(p, TyperArgument) and p.nargs == -1:  # run folders: <path>...
                p.display_type_rich = lambda ctx: "<path>..."
        return params


class _Command(_ReadableHelp, TyperCommand):
    pass


class _Group(_ReadableHelp, TyperGroup):
    pass


app = typer.Typer(
    cls=_Group,
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    help="Speed-governor test campaigns for hydro units: plan, run, validate, report.",
)


def _show_version(value: bool) -> None:
    if value:
        typer.echo(f"campaign {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: bool = typer.Option(False, "--version", callback=_show_version, is_eager=True,
                                 help="Print campaign's version and exit."),
) -> None:
    """Speed-governor test campaigns for hydro units: plan, run, validate, report."""


def _parse_tests(tests: str | None) -> list[int] | None:
    if tests is None:
        return None
    try:
        numbers = [int(x.strip().lstrip("#")) for x in tests.split(",") if x.strip()]
    except ValueError:
        numbers = []
    if not numbers:
        raise CampaignError(
            f"--tests {tests!r}: expected test numbers separated by commas, e.g. 1,4"
        )
    return numbers
