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
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import enum
import json
import os
import platform
import signal
import sys
import tempfile
import threading
import time
import traceback
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import typer
from rich import box
from rich.cells import cell_len
from rich.console import Console
from rich.progress import BarColumn, Progress, ProgressColumn
from rich.table import Table
from rich.text import Text
from typer.core import TyperCommand, TyperGroup, TyperOption
from typer.exceptions import TyperException

from . import __version__
from .errors import CampaignError, SimulationError


class _ReadableHelp:
    """``--help`` that reads like a command's: ``Usage: campaign run [OPTIONS] PLAN`` rather
    than ``{plan}``, and flags shown as flags, without a ``<bool>`` value."""

    def collect_usage_pieces(self, ctx):
        return [p[1:-1] if p.startswith("{") and p.endswith("}") else p
                for p in super().collect_usage_pieces(ctx)]

    def get_params(self, ctx):
        params = super().get_params(ctx)
        for p in params:
            if isinstance(p, TyperOption) and p.is_flag and p.metavar is None:
                p.metavar = ""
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
console = Console()
err_console = Console(stderr=True)


class Source(str, enum.Enum):
    """Where a run's traces come from."""

    sim = "sim"
    bench = "bench"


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


# ----------------------------------------------------------------- how a command ends


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread: whatever cleans up after Ctrl-C (the runner's
    partial folder) cleans up after it too."""


def _raise_terminated(signum, frame):
    signal.signal(signal.SIGTERM, signal.SIG_IGN)  # a second SIGTERM does not cut the cleanup
    raise _Terminated


@contextmanager
def _sigterm_raises():
    """SIGTERM raises :class:`_Terminated` while a command runs (the library installs no
    handler: only the command line decides what a signal means)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous if previous is not None else signal.SIG_DFL)


def _say(*parts) -> None:
    """One line on stderr, never wrapped, never read as markup."""
    err_console.print(Text.assemble(*parts), soft_wrap=True, highlight=False)


def traceback_file(exc: BaseException) -> Path | None:
    """Write an internal error's traceback into the user's log folder (the temporary folder
    if that cannot be written); returns the file, or None if neither can be written."""
    from platformdirs import user_log_dir

    now = _dt.datetime.now()
    name = f"internal-error-{now:%Y%m%d-%H%M%S}-{os.getpid()}.txt"
    text = (f"campaign {__version__}, Python {platform.python_version()}, "
            f"{now.isoformat(timespec='seconds')}\ncommand: {' '.join(sys.argv)}\n\n"
            + "".join(traceback.format_exception(type(exc), exc, exc.__traceback__)))
    for folder in (user_log_dir("campaign", appauthor=False), tempfile.gettempdir()):
        path = Path(folder) / name
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
            return path
        except OSError:
            continue
    return None


@contextmanager
def _outcome():
    """Turn every way a command can end into its line on stderr and its exit code."""
    with _sigterm_raises():
        try:
            yield
        except CampaignError as exc:
            _say(("error:", "bold red"), " ", str(exc))
            raise typer.Exit(2) from None
        except _Terminated:
            _say("terminated (SIGTERM)")
            raise typer.Exit(143) from None
        except KeyboardInterrupt:
            _say("interrupted")
            raise typer.Exit(130) from None
        except (typer.Exit, typer.Abort, TyperException):
            raise  # typer's own exits and usage errors
        except Exception as exc:
            path = traceback_file(exc)
            message = (str(exc).strip().splitlines() or [""])[0]
            where = (f"the traceback is in {path}" if path is not None
                     else "its traceback could not be written")
            _say(("internal error:", "bold red"), f" {type(exc).__name__}"
                 + (f": {message}" if message else "")
                 + f" (a bug in campaign; {where})")
            raise typer.Exit(1) from None


# ----------------------------------------------------------------- progress


class _StageColumn(ProgressColumn):
    """The stage and its item in a column of fixed width, cut with an ellipsis."""

    def __init__(self, width: int):
        super().__init__()
        self.width = width

    def render(self, task) -> Text:
        text = Text(task.fields.get("stage", ""), style="bold")
        item = task.fields.get("item", "")
        if item:
            text.append("  ")
            text.append(item)
        text.truncate(self.width, overflow="ellipsis", pad=True)
        return text


class _CountColumn(ProgressColumn):
    """``k/N`` for a stage with a count, blank for one without."""

    WIDTH = 9

    def render(self, task) -> Text:
        if task.total is None:
            return Text(" " * self.WIDTH)
        return Text(f"{task.completed:.0f}/{task.total:.0f}".rjust(self.WIDTH),
                    style="progress.download")


class _ClockColumn(ProgressColumn):
    """The time since the command started: it runs through every stage."""

    WIDTH = 7

    def __init__(self):
        super().__init__()
        self.start = time.monotonic()

    def render(self, task) -> Text:
        s = int(time.monotonic() - self.start)
        return Text(f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}", style="progress.elapsed")


class ProgressLine:
    """The library's progress callback (:mod:`campaign.progress`) drawn as one line on
    stderr: the stage and its item, a bar (pulsing for a stage without a count), ``k/N`` and
    the time since the command started. Nothing is drawn when stderr is not a terminal.

    Use it as a context manager; ``first_stage`` is shown until the library's first call.
    """

    def __init__(self, first_stage: str = "Loading campaign"):
        width = err_console.width
        bar = max(8, min(24, width // 4))
        gaps = 3  # one space between the four columns
        stage = max(10, width - 1 - bar - _CountColumn.WIDTH - _ClockColumn.WIDTH - gaps)
        self.first_stage = first_stage
        self.progress = Progress(
            _StageColumn(stage), BarColumn(bar_width=bar), _CountColumn(), _ClockColumn(),
            console=err_console, transient=True, disable=not err_console.is_terminal,
            refresh_per_second=8,
        )
        self.task = None
        self.key = None

    def __enter__(self) -> ProgressLine:
        self.progress.start()
        self(self.first_stage, 0, None)
        return self

    def __exit__(self, *exc) -> bool:
        self.progress.stop()
        return False

    def __call__(self, stage: str, done: int, total: int | None, item: str = "") -> None:
        item = " ".join(str(item).split())
        if (stage, total) != self.key:  # a new stage: a new task, its bar from the start
            if self.task is not None:
                self.progress.remove_task(self.task)
            self.task = self.progress.add_task("", total=total, completed=done, stage=stage,
                                               item=item)
            self.key = (stage, total)
        else:
            self.progress.update(self.task, completed=done, item=item)


# ----------------------------------------------------------------- tables


@dataclass
class Col:
    """A column of a terminal table.

    Cells that do not wrap (identifiers, numbers) are always shown whole; cells that wrap
    (titles, free text) wrap at spaces and are never narrower than their longest word (up
    to ``cap`` characters; a longer word is cut with an ellipsis, never broken across
    lines). When the terminal is too narrow, the columns of highest ``drop`` go first
    (0: never dropped).
    """

    header: str
    cells: list
    justify: str = "left"
    wrap: bool = False
    drop: int = 0
    cap: int | None = 24
    style: str | None = None

    def texts(self) -> list[Text]:
        return [c if isinstance(c, Text) else Text(str(c)) for c in self.cells]

    def widths(self) -> tuple[int, int]:
        """(least, natural) width of the column's content."""
        plains = [self.header] + [t.plain for t in self.texts()]
        natural = max([cell_len(line) for p in plains for line in p.split("\n")] + [1])
        if not self.wrap:
            return natural, natural
        word = max([cell_len(w) for p in plains for w in p.split()] + [1])
        least = word if self.cap is None else min(word, self.cap)
        return min(least, natural), natural


def _chrome(n: int) -> int:
    """Width the table's separators and padding take (box.SIMPLE_HEAD, no edge)."""
    return 3 * n - 3


def fit_table(title: str | None, layouts: list[list[Col]], width: int) -> Table:
    """A table for a terminal ``width`` wide: the first of ``layouts`` that fits whole, or
    the last with columns dropped (highest ``drop`` first) until it fits."""
    cols = layouts[-1]
    for candidate in layouts:
        if sum(c.widths()[0] for c in candidate) + _chrome(len(candidate)) <= width:
            cols = candidate
            break
    else:
        cols = list(cols)
        while sum(c.widths()[0] for c in cols) + _chrome(len(cols)) > width:
            droppable = [c for c in cols if c.drop]
            if not droppable:
                break
            cols.remove(max(droppable, key=lambda c: c.drop))
    sizes = [c.widths() for c in cols]
    widths = [least for least, _ in sizes]
    room = width - _chrome(len(cols)) - sum(widths)
    while room > 0:  # the room left goes to the wrapping columns that can use it
        short = [(natural - w, i) for i, ((_, natural), w, c) in
                 enumerate(zip(sizes, widths, cols, strict=True)) if c.wrap and natural > w]
        if not short:
            break
        widths[max(short)[1]] += 1
        room -= 1
    table = Table(title=Text(title, style="italic") if title else None, box=box.SIMPLE_HEAD,
                  show_edge=False, pad_edge=False, header_style="bold")
    for c, w in zip(cols, widths, strict=True):
        table.add_column(Text(c.header), justify=c.justify, width=w, no_wrap=not c.wrap,
                         overflow="ellipsis", style=c.style)
    columns = [c.texts() for c in cols]
    for row in zip(*columns, strict=True):
        table.add_row(*row)
    return table


def percent(fraction: float, digits: int = 2, signed: bool = False) -> str:
    """A fraction in per cent, rounded; a value that rounds to zero is 0, never -0."""
    value = round(100 * fraction, digits) + 0.0
    if value == 0:
        value = 0.0
    return f"{value:{'+' if signed and value else ''}.{digits}f} %"


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _print(out: Console, *parts) -> None:
    out.print(Text.assemble(*parts), highlight=False)


def _bullets(out: Console, marker: Text, lines: list[str]) -> None:
    """Lines of prose after a marker, wrapped at spaces under their first word."""
    if not lines:
        return
    grid = Table.grid(padding=(0, 1))
    grid.add_column(no_wrap=True)
    grid.add_column()
    for line in lines:
        grid.add_row(marker, Text(line))
    out.print(grid)


# ----------------------------------------------------------------- plan


DISTURBANCE_LABELS = {
    "frequency_step": "freq. step", "frequency_ramp": "freq. ramp",
    "frequency_sweep": "freq. sweep", "sinus": "freq. sinus", "gate_ramp": "gate ramp",
    "load_step": "load step", "file": "from file",
}


def amplitude_text(disturbance) -> str:
    """A disturbance's size in a few characters: ``-0.005 pu``, ``+0.001 pu/s``, ``±0.005 pu``."""
    d = disturbance
    if d.kind in ("frequency_step", "load_step"):
        return f"{d.amplitude_pu:+g} pu"
    if d.kind in ("frequency_ramp", "gate_ramp"):
        return f"{d.rate_pu_per_s:+g} pu/s"
    if d.kind in ("frequency_sweep", "sinus"):
        return f"±{d.crest_pu:g} pu"
    return f"{d.target}: {d.value_column}"


def plan_summary(plan_path: Path) -> dict:
    """Validate a plan and compute what the summary shows (used by ``campaign plan``)."""
    from .plan import load_plan
    from .report.planning import plan_days
    from .simulator import initial_conditions

    plan = load_plan(plan_path)
    u = plan.unit
    planned_day = {p.test.number: d.number for d in plan_days(plan) for p in d.tests}
    tests = []
    for t in plan.tests:
        try:
            ic, _ = initial_conditions(plan, t)
        except SimulationError as exc:
            raise SimulationError(f"{plan_path}: {exc}") from None
        tests.append({
            "number": t.number,
            "title": t.title,
            "mode": t.mode,
            "feedback": t.feedback or plan.governor.feedback,
            "disturbance": t.disturbance.kind,
            "disturbance_parameters": t.disturbance.model_dump(mode="json"),
            "amplitude": amplitude_text(t.disturbance),
            "day": t.day,
            "planned_day": planned_day[t.number],
            "duration_s": t.duration_s,
            "power_mw": ic.power_mw,
            "gross_head_m": ic.gross_head_m,
            "stroke_pct_planned": ic.stroke_pct_planned,
            "stroke_pct_computed": ic.stroke_pct,
            "net_head_m": ic.net_head_m,
            "flow_m3s": ic.flow_m3s,
            "pss": t.pss,
            "anticipated": len(t.anticipated),
        })
    return {
        "plan": str(plan_path),
        "campaign": plan.campaign.model_dump(mode="json"),
        "unit": {
            "rated_mva": u.rated_mva,
            "rated_turbine_power_mw": u.rated_turbine_power_mw,
            "rated_net_head_m": u.rated_net_head_m,
            "rated_flow_m3s": u.rated_flow_m3s,
            "rated_efficiency_pu": u.rated_efficiency_pu,
            "gross_head_m": u.gross_head_m,
            "head_loss_at_rated_flow_m": u.head_loss_at_rated_flow_m,
            "water_starting_time_s": u.tw_s,
            "water_starting_time_source": "stated" if u.water_starting_time_s else "Equation 1",
            "inertia_constant_s": u.inertia_constant_s,
            "characteristics": "polynomial" if u.characteristics.polynomial else "table",
        },
        "tests": tests,
    }


PREPARATION_ROWS = [
    ("rated_mva", "Generator rated MVA"),
    ("rated_turbine_power_mw", "Rated turbine power [MW]"),
    ("rated_net_head_m", "Rated net head [m]"),
    ("rated_flow_m3s", "Rated flow [m3/s]"),
    ("rated_efficiency_pu", "Rated efficiency [pu]"),
    ("gross_head_m", "Gross head [m]"),
    ("head_loss_at_rated_flow_m", "Head loss at rated flow [m]"),
    ("water_starting_time_s", "Water starting time [s]"),
    ("inertia_constant_s", "Inertia constant H [s on MVA]"),
    ("characteristics", "Characteristics"),
]


def render_plan(summary: dict, out: Console) -> None:
    """The plan's summary: campaign, preparation data, the tests table."""
    c, u, tests = summary["campaign"], summary["unit"], summary["tests"]
    _print(out, (str(c["title"]), "bold"), f" - {c['plant']}, {c['unit']}")
    _print(out, f"{_plural(c['days'], 'day')} of {c['hours_per_day']:g} h from "
                f"{c['start_date']}, engineer {c['engineer']}")
    values = []
    for key, _ in PREPARATION_ROWS:
        v = u[key]
        text = f"{v:.4g}" if isinstance(v, float) else str(v)
        if key == "water_starting_time_s":
            text += f" ({u['water_starting_time_source']})"
        values.append(text)
    prep = fit_table("Preparation data", [[
        Col("", [label for _, label in PREPARATION_ROWS], wrap=True, cap=None),
        Col("", values, wrap=True),
    ]], out.width)
    prep.show_header = False
    out.print(prep)

    def stroke(t):
        planned = t["stroke_pct_planned"]
        return f"{'-' if planned is None else f'{planned:.1f}'}/{t['stroke_pct_computed']:.1f}"

    columns = [
        Col("#", [str(t["number"]) for t in tests], justify="right"),
        Col("day", [str(t["planned_day"]) for t in tests], justify="right"),
        Col("title", [t["title"] for t in tests], wrap=True, cap=20),
        Col("mode", [t["mode"].replace("_loop", "") for t in tests], drop=6),
        Col("feedback", [t["feedback"] for t in tests], drop=4),
        Col("disturbance", [DISTURBANCE_LABELS.get(t["disturbance"], t["disturbance"])
                            + (" + PSS" if t["pss"] else "") for t in tests], wrap=True),
        Col("amplitude", [t["amplitude"] for t in tests], justify="right"),
        Col("P0 MW", [f"{t['power_mw']:.1f}" for t in tests], justify="right", drop=2),
        Col("gross m", [f"{t['gross_head_m']:.1f}" for t in tests], justify="right", drop=7),
        Col("stroke %", [stroke(t) for t in tests], justify="right", drop=3),
        Col("s", [f"{t['duration_s']:g}" for t in tests], justify="right", drop=5),
    ]
    out.print(fit_table("Tests, their day and initial conditions (stroke: as planned/from "
                        "the model)", [columns], out.width))


def _report_json(result) -> dict:
    return {k: str(v) if isinstance(v, Path) else v
            for k, v in dataclasses.asdict(result).items()}


def _emit_json(data) -> None:
    typer.echo(json.dumps(data, indent=1))


@app.command("plan", cls=_Command)
def plan_cmd(
    plan: Path = typer.Argument(..., metavar="PLAN", help="The plan's YAML file."),
    as_json: bool = typer.Option(False, "--json", help="Print the summary (with --print: "
                                 "the printout's file and pages) as JSON."),
    print_: bool = typer.Option(False, "--print", help="Write the daily planning printout "
                                "(PDF): one page per test day."),
    out: Path | None = typer.Argument(None, metavar="PDF", help="With --print: the PDF to "
                                      "write (PLAN's name with -planning.pdf if absent)."),
    templates: Path | None = typer.Option(None, metavar="DIR", help="A folder of templates "
                                          "in front of the defaults (with --print)."),
    html: bool = typer.Option(False, "--html", help="Keep the intermediate HTML (with --print)."),
):
    """Validate a plan and print its preparation data, tests and computed initial conditions."""
    with _outcome():
        if print_:
            from .report import render_planning
            from .report.planning import default_planning_pdf

            with ProgressLine("Writing the planning"):
                plan_summary(plan)  # the plan must load and every test must be reachable
                target = out or default_planning_pdf(plan)
                if target.exists():
                    raise CampaignError(f"{target}: exists already; not overwritten (give "
                                        "another file name)")
                result = render_planning(plan, target, templates_dir=templates,
                                         keep_html=html)
            if as_json:
                _emit_json(_report_json(result))
            else:
                _print(console, "Planning: ", (str(result.pdf), "bold"),
                       f" ({_plural(result.pages, 'page')})")
            return
        summary = plan_summary(plan)
        if as_json:
            typer.echo(json.dumps(summary, indent=2))
        else:
            render_plan(summary, console)


# ----------------------------------------------------------------- run


VERDICT_STYLE = {"pass": "green", "fail": "bold red", "not computed": "yellow",
                 "not judged": "dim"}


def run_json(summary) -> dict:
    """What ``campaign run --json`` prints: the folder, each test's analysis, the skipped."""
    return {"folder": str(summary.folder),
            "tests": {str(n): a.to_dict() for n, a in summary.analyses.items()},
            "skipped": summary.skipped}


def render_run(data: dict, out: Console) -> None:
    """The anticipated-against-actual table of a run, its tally and its folder."""
    from .report.formatting import fmt_expected, fmt_value

    rows, counts = [], {}
    for number, res in data["tests"].items():
        for e in res["expectations"]:
            counts[e["verdict"]] = counts.get(e["verdict"], 0) + 1
            metric = "" if e.get("metric") is None else f"{e['metric']}({e.get('signal') or ''})"
            rows.append((number, e.get("text") or "", metric, fmt_expected(e),
                         fmt_value(e.get("actual")),
                         Text(e["verdict"], style=VERDICT_STYLE.get(e["verdict"], ""))))

    def col(i, header, **kw):
        return Col(header, [r[i] for r in rows], **kw)

    def stacked():
        cells = []
        for r in rows:
            cell = Text(r[1])
            if r[2]:
                cell.append(("\n" if r[1] else "") + r[2], style="cyan")
            cells.append(cell)
        return Col("anticipated / metric", cells, wrap=True, cap=None)

    number = col(0, "#", justify="right")
    tail = [col(3, "expected", justify="right", drop=2), col(4, "actual", justify="right"),
            col(5, "verdict")]
    out.print(fit_table("Anticipated and actual results", [
        [number, col(1, "anticipated", wrap=True, cap=16), col(2, "metric"), *tail],
        [number, stacked(), *tail],
    ], out.width))
    tally = ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
    _print(out, _plural(len(data["tests"]), "test"), f": {tally}" if tally else "")
    if data["skipped"]:
        _print(out, "Skipped (no recording): #" + ", #".join(map(str, data["skipped"])))
    _print(out, "Run folder: ", (data["folder"], "bold"))


@app.command("run", cls=_Command)
def run_cmd(
    plan: Path = typer.Argument(..., metavar="PLAN", help="The plan's YAML file, or a run "
                                "folder to run again from its own plan and input copies."),
    source: Source = typer.Option(
        Source.sim, help="Where the traces come from: sim (the simulator) or bench (the "
        "recordings the plan's tests declare; tests without one are skipped)."),
    out: Path | None = typer.Option(None, metavar="RUN_DIR", help="Run folder to create "
                                    "(must not exist); runs/<plan>-<time> if absent."),
    tests: str | None = typer.Option(None, metavar="N,N...", help="Test numbers to run, "
                                     "e.g. 1,4 (all if absent)."),
    as_json: bool = typer.Option(False, "--json", help="Print the run's summary as JSON."),
):
    """Run a plan's tests, analyse them, judge the anticipated results, write the run folder."""
    with _outcome():
        with ProgressLine() as bar:
            from .runner import run_plan

            summary = run_plan(plan, out=out, source=source.value, tests=_parse_tests(tests),
                               progress=bar)
        data = run_json(summary)
        if as_json:
            _emit_json(data)
        else:
            render_run(data, console)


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


# ----------------------------------------------------------------- validate


def render_validation(result: dict, out: Console) -> None:
    """The verdict, findings, warnings, NRMSE per test and signal, the hypotheses tried."""
    style = {"extended": "bold green", "adequate": "green", "unexplained": "bold yellow"}
    _print(out, "Verdict: ", (result["verdict"], style.get(result["verdict"], "")))
    _bullets(out, Text("-"), result["findings"])
    _bullets(out, Text("warning:", style="yellow"), result["warnings"])
    rows = [(n, sig, v) for n, sigs in result["nrmse"].items() for sig, v in sigs.items()]
    out.print(fit_table("NRMSE: plan's model, extended model", [[
        Col("#", [n for n, _, _ in rows], justify="right"),
        Col("signal", [s for _, s, _ in rows]),
        Col("plan", [percent(v["baseline"]) for *_, v in rows], justify="right"),
        Col("extended", [percent(v["extended"]) for *_, v in rows], justify="right"),
        Col("gain", [percent(v["baseline"] - v["extended"], signed=True) for *_, v in rows],
            justify="right"),
    ]], out.width))
    ranking = result["ranking"]
    if not ranking:
        _print(out, "Hypotheses tried: none (the plan's model is within the noise)"
               if result["verdict"] == "adequate" else "Hypotheses tried: none")
    else:
        params = [[f"{k}={v:.4g}" for k, v in r["parameters"].items()] for r in ranking]
        head = [Col("round", [str(r["round"]) for r in ranking], justify="right", drop=3)]
        tail = [
            Col("ΔBIC", [f"{r['delta_bic']:.0f}" for r in ranking], justify="right"),
            Col("removed", [percent(r["residual_share_removed"], 0) for r in ranking],
                justify="right", drop=2),
            Col("cross-val.", [r["cross_validation"] for r in ranking], justify="right",
                drop=1),
            Col("kept", ["yes" if r["kept"] else "" for r in ranking]),
        ]
        name = Col("hypothesis", [r["name"] for r in ranking])
        stacked = Col("hypothesis / parameters", [  # 'name = value' wraps before the '='
            Text(r["name"]) + Text("".join(f"\n {p.replace('=', ' = ')}" for p in ps),
                                   style="cyan")
            for r, ps in zip(ranking, params, strict=True)], wrap=True, cap=None)
        out.print(fit_table("Hypotheses tried", [
            [*head, name, *tail, Col("parameters", [", ".join(p) for p in params],
                                     wrap=True, cap=None)],
            [*head, stacked, *tail],
        ], out.width))
    written = [str(Path(result["run"]) / "validation.json")]
    if result.get("extended_plan"):
        written.append(result["extended_plan"])
    _print(out, "Written: ", ", ".join(written))
    if result.get("replaced"):
        _print(out, "Earlier validation: ", result["replaced"])
    _bullets(out, Text("stale:", style="yellow"), result.get("stale_reports") or [])


@app.command("validate", cls=_Command)
def validate_cmd(
    run_dir: Path = typer.Argument(..., metavar="RUN_DIR", help="A bench run folder "
                                   "(campaign run PLAN --source bench)."),
    tests: str | None = typer.Option(None, metavar="N,N...", help="Test numbers to use, "
                                     "e.g. 1,2,3,4 (all if absent)."),
    write_plan: Path | None = typer.Option(None, "--write-plan", metavar="PLAN",
                                           help="Write the plan with the fitted extensions "
                                           "here (must not exist)."),
    as_json: bool = typer.Option(False, "--json", help="Print validation.json."),
):
    """Replay a bench run on the plan's model, name what it gets wrong, extend and calibrate it."""
    with _outcome():
        with ProgressLine() as bar:
            from .validation.validate import validate_run

            result = validate_run(run_dir, tests=_parse_tests(tests), write_plan=write_plan,
                                  progress=bar)
        if as_json:
            _emit_json(result)
        else:
            render_validation(result, console)


# ----------------------------------------------------------------- report


def render_report_lines(result, out: Console) -> None:
    _print(out, "Report: ", (str(result.pdf), "bold"),
           f" ({_plural(result.pages, 'page')}, {_plural(result.figures, 'figure')}, "
           f"{result.seconds:.1f} s)")
    _print(out, "Discussion: ", str(result.discussion), " (edit it and render again)")
    if result.html:
        _print(out, "HTML: ", str(result.html))
    _bullets(out, Text("warning:", style="yellow"), list(result.warnings))


@app.command("report", cls=_Command)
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
            from .report import render_report

            result = render_report(run_dir, out_pdf=out, templates_dir=templates,
                                   keep_html=html, progress=bar, force=force)
        if as_json:
            _emit_json(_report_json(result))
        else:
            render_report_lines(result, console)


# ----------------------------------------------------------------- demo


def example_plan() -> Path:
    """The bundled example plan (the methodology's example unit)."""
    from .report.demo import example_plan as bundled

    return bundled()


def demo_json(demo) -> dict:
    """What ``campaign demo --json`` prints: the folder, each run's and report's summary."""
    return {"folder": str(demo.folder), "plan": str(demo.plan),
            "runs": {source: run_json(s) for source, s in demo.runs.items()},
            "reports": {source: _report_json(r) for source, r in demo.reports.items()},
            "notes": list(demo.notes)}


@app.command("demo", cls=_Command)
def demo_cmd(
    out: Path | None = typer.Option(None, metavar="DIR", help="Folder to create for the demo "
                                    "(must not exist); runs/demo-<time> if absent."),
    as_json: bool = typer.Option(False, "--json", help="Print both runs' and reports' "
                                 "summaries as JSON."),
):
    """Run the bundled example on the simulator and its bench recordings; render both reports."""
    with _outcome():
        plan = example_plan()
        if not as_json:
            _print(console, "Example plan: ", str(plan))
        with ProgressLine() as bar:
            from .report.demo import run_demo

            demo = run_demo(out, progress=bar, plan=plan)
        data = demo_json(demo)
        if as_json:
            _emit_json(data)
            return
        for source, run in data["runs"].items():
            console.rule(Text(f"{'Simulated' if source == 'sim' else 'Bench'} run"))
            render_run(run, console)
        for source, rep in demo.reports.items():
            _print(console, f"{'Simulation' if source == 'sim' else 'Bench'} report: ",
                   (str(rep.pdf), "bold"), f" ({_plural(rep.pages, 'page')})")


def main() -> None:  # pragma: no cover
    app()
