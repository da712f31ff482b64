"""Run a plan: simulate every test and write a run folder.

A run folder holds ``manifest.json`` (plan checksum, package versions, time, per-unit bases,
initial conditions), ``plan.yaml`` (the plan as run) and ``tests/<N>/trace.csv``. It is
written under a hidden temporary name and renamed when complete, so that a failed run
leaves nothing behind; an existing folder is never written into.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import platform
from collections.abc import Iterable
from dataclasses import asdict, dataclass, field
from pathlib import Path

from . import __version__
from . import run_folder as rf
from .errors import RunError, SimulationError
from .plan import Plan, load_plan
from .progress import Progress, no_progress
from .run_folder import default_run_folder  # noqa: F401  (part of the runner's interface)
from .signals import BY_NAME, per_unit_bases
from .simulator import SimulationResult, simulate

PACKAGES = ("numpy", "scipy", "pandas", "numba", "pydantic", "PyYAML", "typer")
MEASURED_INITIAL = (("TU_pelec", "power_mw"), ("gate", "stroke_pct"), ("head", "net_head_m"),
                    ("flow", "flow_m3s"))
"""A bench test's initial conditions as measured: (signal, the manifest's key in the signal's
engineering unit)."""


@dataclass(frozen=True)
class RunSummary:
    """What a run produced: the folder, each test's trace (``results``) and its analysis
    (``analyses``, :class:`~campaign.analysis.records.TestResult` by test number)."""

    folder: Path
    results: dict
    analyses: dict
    skipped: list = field(default_factory=list)


def _versions() -> dict[str, str]:
    out = {"campaign": __version__, "python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def write_trace(trace, path: Path) -> None:
    """Write a test's trace as CSV: ``time_s`` and each signal with its unit suffix
    (:meth:`campaign.trace.Trace.write_csv`)."""
    trace.write_csv(path)


def read_signal_file(plan_dir: Path, test) -> tuple:
    """Read a ``file`` disturbance: (time from the disturbance [s], values [pu]).

    Raises
    ------
    RunError
        If the file or one of its columns is missing or not numeric.
    """
    import numpy as np
    import pandas as pd

    d = test.disturbance
    path = plan_dir / d.path
    where = f"tests[#{test.number}].disturbance.path: {path}"
    try:
        table = pd.read_csv(path, sep=None, engine="python")
    except FileNotFoundError:
        raise RunError(f"{where}: no such file") from None
    except (OSError, ValueError, pd.errors.ParserError) as exc:
        raise RunError(f"{where}: cannot read it as CSV ({exc})") from None
    for column in (d.time_column, d.value_column):
        if column not in table.columns:
            raise RunError(f"{where}: no column {column!r} (columns: {', '.join(map(str, table.columns))})")
    try:
        t = table[d.time_column].to_numpy(dtype=float)
        v = table[d.value_column].to_numpy(dtype=float)
    except ValueError:
        raise RunError(f"{where}: the columns {d.time_column!r} and {d.value_column!r} must be numbers") from None
    if t.size < 2 or np.any(~np.isfinite(t)) or np.any(~np.isfinite(v)) or np.any(np.diff(t) <= 0):
        raise RunError(f"{where}: needs at least 2 finite samples at increasing times")
    return t, v


def simulate_plan(
    plan: Plan,
    tests: Iterable[int] | None = None,
    progress: Progress | None = None,
    plan_dir: str | Path = ".",
) -> dict[int, SimulationResult]:
    """Simulate the plan's tests (all, or the numbers given), in the plan's order.

    ``file`` disturbances are read relative to ``plan_dir``; a ``playback`` is driven by its
    test's recording (:func:`campaign.validation.replay.replay`: from the record's operating
    point, as its recorder records).
    """
    progress = progress or no_progress
    chosen = [t for t in plan.tests if tests is None or t.number in set(tests)]
    results = {}
    for i, test in enumerate(chosen):
        progress("Simulating", i, len(chosen), f"#{test.number} {test.title}")
        if test.disturbance.kind == "playback":  # the recording drives it, as it happened
            from .bench import load_bench_test
            from .validation.replay import replay

            results[test.number] = replay(plan, test, load_bench_test(plan, test, plan_dir))
            continue
        signal = None
        if test.disturbance.kind == "file":
            signal = read_signal_file(Path(plan_dir), test)
        results[test.number] = simulate(plan, test, signal=signal)
    progress("Simulating", len(chosen), len(chosen))
    return results


def import_plan(
    plan: Plan,
    tests: Iterable[int] | None = None,
    progress: Progress | None = None,
    plan_dir: str | Path = ".",
) -> tuple[dict, list[int]]:
    """Import the bench recordings of the plan's tests.

    Returns the traces of the tests that have a recording and the numbers of those skipped
    because they have none (unless asked for by number: then it is an error).
    """
    from .bench import load_bench_test

    wanted = None if tests is None else set(tests)
    chosen = [t for t in plan.tests if wanted is None or t.number in wanted]
    missing = [t.number for t in chosen if t.recording is None]
    if wanted is not None and missing:
        raise RunError(
            f"--tests: test #{', #'.join(map(str, missing))} has no 'recording' in the plan; "
            f"tests with one: {', '.join(f'#{t.number}' for t in plan.tests if t.recording)}"
        )
    chosen = [t for t in chosen if t.recording is not None]
    if not chosen:
        raise RunError("--source bench: no test of the plan declares a 'recording'")
    progress = progress or no_progress
    traces = {}
    for i, test in enumerate(chosen):
        progress("Importing", i, len(chosen), f"#{test.number} {test.recording.file}")
        traces[test.number] = load_bench_test(plan, test, plan_dir)
    progress("Importing", len(chosen), len(chosen))
    return traces, missing


def _analyse(plan: Plan, traces: dict, progress: Progress | None = None) -> dict:
    progress = progress or no_progress
    progress("Analysis", 0, len(traces))
    from .analysis.results import analyse_test

    out = {}
    for i, (number, tr) in enumerate(traces.items()):
        progress("Analysis", i, len(traces), f"#{number} {plan.test(number).title}")
        out[number] = analyse_test(plan, plan.test(number), tr.time_s, tr.signals,
                                   tr.stop_time_s)
    progress("Analysis", len(traces), len(traces))
    return out


def _resolve_plan(plan_path: Path) -> tuple[Path, Path, rf.RunFolder | None]:
    """The plan file and the folder its file names are relative to.

    A run folder (or its ``plan.yaml``) runs again from its own copies: its plan as run, and
    the recordings and disturbance files under ``inputs/``, each checked against the
    manifest's checksum.
    """
    if plan_path.is_dir() or (plan_path.name == rf.PLAN_COPY
                              and (plan_path.parent / rf.MANIFEST).is_file()):
        folder = plan_path if plan_path.is_dir() else plan_path.parent
        run = rf.open_run(folder, results=False)
        if run.warnings:
            raise RunError(f"{run.warnings[0]}; a run folder runs again only as it was made")
        return folder / rf.PLAN_COPY, run.input_dir, run
    return plan_path, plan_path.parent, None


def _check_copies(run: rf.RunFolder, plan: Plan, chosen: Iterable[int], source: str,
                  plan_dir: Path) -> None:
    """Every input a re-run reads from a run folder is there and unchanged."""
    entries = {e.get("declared"): e for e in run.manifest.get("inputs") or []}
    for declared, path in _input_files(plan, chosen, source, plan_dir):
        e = entries.get(declared)
        where = f"{run.folder / rf.MANIFEST}: inputs"
        if e is None:
            raise RunError(f"{where}: no copy of {declared!r} in the run folder; it was not "
                           "part of the run (run the original plan)")
        target = path if e.get("copy") is None else run.path(e["copy"], f"inputs {declared!r}")
        if not target.is_file():
            raise RunError(f"{where}: {target} is missing")
        if rf.sha256_file(target) != e.get("sha256"):
            raise RunError(f"{target}: differs from the file the run read (its SHA-256 differs "
                           "from the manifest's); not run")


def _input_files(plan: Plan, chosen: Iterable[int], source: str,
                 plan_dir: Path) -> list[tuple[str, Path]]:
    """The files the chosen tests read, ``(name as the plan gives it, file)``: recordings
    (a COMTRADE record with its partner file) or disturbance files."""
    from pathlib import PurePosixPath

    files = []
    wanted = set(chosen)
    for t in plan.tests:
        if t.number not in wanted:
            continue
        if t.recording is not None and (source == "bench" or t.disturbance.kind == "playback"):
            declared = t.recording.file
            files.append((declared, plan_dir / declared))
            if (t.recording.format or "") == "comtrade" or \
                    Path(declared).suffix.lower() in (".cfg", ".dat"):
                from .bench.comtrade import comtrade_files

                for partner in comtrade_files(plan_dir / declared):
                    if partner is not None and partner.is_file() and \
                            partner.name != Path(declared).name:
                        files.append((str(PurePosixPath(declared).with_name(partner.name)),
                                      partner))
        elif source == "sim" and t.disturbance.kind == "file":
            files.append((t.disturbance.path, plan_dir / t.disturbance.path))
    return files


def run_plan(
    plan_path: str | Path,
    out: str | Path | None = None,
    source: str = "sim",
    tests: Iterable[int] | None = None,
    progress: Progress | None = None,
) -> RunSummary:
    """Run a plan and write its run folder.

    Parameters
    ----------
    plan_path : path
        The plan file, or a run folder: then its own plan and the copies of its inputs are
        run again (its own tests, if ``tests`` is absent).
    out : path, optional
        The run folder to create; ``runs/<plan>-<time>`` if absent. It must not exist.
    source : {'sim', 'bench'}
        Where the traces come from: the simulator, or the bench recordings the plan's tests
        declare (tests without one are skipped).
    tests : iterable of int, optional
        Test numbers to run; all if absent.
    progress : callable(stage, done, total, item), optional
        Told each stage: reading the plan, each test simulated or imported, each test
        analysed, writing the folder (see :mod:`campaign.progress`).

    Raises
    ------
    PlanError, SimulationError, RunError
    """
    progress = progress or no_progress
    progress("Reading the plan", 0, None, str(plan_path))
    plan_path, plan_dir, earlier = _resolve_plan(Path(plan_path))
    plan = load_plan(plan_path)
    if earlier is not None and tests is None:  # a run folder runs again the tests it ran
        tests = [e["number"] for e in earlier.manifest["tests"]]
    plan_bytes = plan_path.read_bytes()  # the plan as run, even if edited meanwhile
    if source not in ("sim", "bench"):
        raise RunError(f"--source {source}: unknown source; expected 'sim' or 'bench'")
    if tests is not None:
        known = {t.number for t in plan.tests}
        missing = sorted(set(tests) - known)
        if missing:
            raise RunError(
                f"{plan_path}: no test #{', #'.join(map(str, missing))} in the plan "
                f"(tests: {', '.join(f'#{n}' for n in sorted(known))})"
            )
    folder = Path(out) if out is not None else rf.default_run_folder(
        earlier.folder.name if earlier else plan_path)
    if folder.exists():
        raise RunError(f"{folder}: the run folder exists already; runs are never overwritten, "
                       "choose another --out")
    if earlier is not None:
        _check_copies(earlier, plan,
                      [t.number for t in plan.tests if tests is None or t.number in set(tests)],
                      source, plan_dir)

    skipped: list[int] = []
    if source == "sim":
        try:
            traces = simulate_plan(plan, tests, progress, plan_dir=plan_dir)
        except SimulationError as exc:
            raise SimulationError(f"{plan_path}: {exc}") from None
    else:
        traces, skipped = import_plan(plan, tests, progress, plan_dir=plan_dir)
    analyses = _analyse(plan, traces, progress)
    inputs = _input_files(plan, traces, source, plan_dir)
    progress("Writing the run folder", 0, None, str(folder))
    write_run_folder(folder, plan_path, plan, source, traces, analyses, inputs, skipped,
                     plan_bytes, plan_dir)
    return RunSummary(folder, traces, analyses, skipped)


def _initial_conditions(plan: Plan, number: int, trace) -> dict:
    """Initial conditions as planned (the model's steady state) and, for a bench trace, as
    measured before the disturbance."""
    from .analysis.step import levels
    from .simulator import initial_conditions

    simulated = isinstance(trace, SimulationResult)
    initial = trace.initial if simulated else initial_conditions(plan, plan.test(number))[0]
    out = {"model": asdict(initial)}
    if not simulated:
        measured = {}
        for name, key in MEASURED_INITIAL:
            if name in trace.signals:
                lv = levels(trace.time_s, trace.signals[name], plan.test(number).start_s)
                measured[key] = lv.initial * BY_NAME[name].per_pu(plan.unit)
        out["measured"] = measured
    return out


def write_run_folder(folder: Path, plan_path: Path, plan: Plan, source: str, traces: dict,
                     analyses: dict, inputs: list[tuple[str, Path]],
                     skipped: list | None = None, plan_bytes: bytes | None = None,
                     plan_dir: Path | None = None) -> None:
    """Write a complete run folder atomically (temporary name, then rename).

    ``inputs`` are the files the plan named, ``(name in the plan, file)``: they are copied
    into the folder's ``inputs/`` with their checksums.
    """
    plan_bytes = plan_bytes if plan_bytes is not None else plan_path.read_bytes()
    plan_dir = plan_dir if plan_dir is not None else plan_path.parent

    def write(tmp: Path) -> None:
        (tmp / rf.PLAN_COPY).write_bytes(plan_bytes)
        entries = []
        for number, trace in traces.items():
            tdir = tmp / "tests" / str(number)
            tdir.mkdir(parents=True)
            write_trace(trace, tdir / "trace.csv")
            test = plan.test(number)
            entries.append({
                "number": number,
                "title": test.title,
                "mode": test.mode,
                "disturbance": test.disturbance.kind,
                "start_s": test.start_s,
                "duration_s": test.duration_s,
                "trace": f"tests/{number}/trace.csv",
                "sha256": rf.sha256_file(tdir / "trace.csv"),
                "signals": sorted(trace.signals),
                "initial_conditions": _initial_conditions(plan, number, trace),
                "stop_time_s": trace.stop_time_s,
                "recorded_rate_hz": getattr(trace, "recorded_rate_hz", None),
                "notes": list(trace.notes),
            })
        mirror, copies = rf.copy_inputs(tmp, plan_dir, inputs)
        from .analysis.characteristics import characteristics_summary
        from .analysis.records import RunResults
        from .results_io import write_json

        write_json(tmp / rf.RESULTS, RunResults(source=source, tests=analyses,
                                               characteristics=characteristics_summary(plan)))
        manifest = {
            "campaign": plan.campaign.title,
            "plant": plan.campaign.plant,
            "unit": plan.campaign.unit,
            "source": source,
            "created": rf.now_iso(),
            "plan": {"file": str(plan_path), "sha256": hashlib.sha256(plan_bytes).hexdigest(),
                     "copy": rf.PLAN_COPY},
            "inputs": [{"file": str(plan_path),
                        "sha256": hashlib.sha256(plan_bytes).hexdigest()}] + copies,
            "input_folder": mirror,
            "results_sha256": rf.sha256_file(tmp / rf.RESULTS),
            "versions": _versions(),
            "per_unit_bases": per_unit_bases(plan),
            "simulation": plan.simulation.model_dump(),
            "tests": entries,
            "skipped": [{"number": n, "reason": "no recording in the plan"}
                        for n in (skipped or [])],
            "reports": [],
        }
        from .results_io import plain, rounded  # numbers as results.json holds them

        (tmp / rf.MANIFEST).write_text(json.dumps(rounded(plain(manifest)), indent=2,
                                                  default=str) + "\n")

    rf.create_folder(folder, write)
