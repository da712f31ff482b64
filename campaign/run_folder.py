"""The run folder: its layout, how it is written, and how it is read back with every check.

A run folder is what ``campaign run`` made, and what ``validate`` and ``report`` read::

    manifest.json          what was run: plan checksum, inputs, versions, bases, tests,
                           and the reports made from the run
    plan.yaml              the plan as run (its bytes)
    results.json           the analysis of every test
    tests/<N>/trace.csv    each test's trace
    inputs/...             copies of the files the plan names (recordings, disturbance
                           files), at their place relative to the plan: ``campaign run
                           RUN_DIR`` runs the folder again from them
    validation.json        ``campaign validate``; earlier ones kept as validation-<k>.json
    validation/<N>.csv     its overlays (validation-<k>/ for the earlier ones)
    discussion.md          the engineer's discussion (``campaign report``)
    report.pdf             ``campaign report``

A folder received from someone else is read without trusting it: every path it names must
stay inside it, every file whose checksum the manifest holds is checked (a difference is a
warning, a malformed file an error naming the file and the key), and only what the tool
wrote itself is ever replaced.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import re
import shutil
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

import numpy as np

from .errors import CampaignError, RunError

MANIFEST = "manifest.json"
PLAN_COPY = "plan.yaml"
RESULTS = "results.json"
VALIDATION = "validation.json"
INPUTS = "inputs"
REQUIRED = (MANIFEST, PLAN_COPY, RESULTS)
MAX_JSON_BYTES = 200_000_000
"""A run's JSON files are a few MB at most; a larger one is not a run's."""

_PARTIAL = re.compile(r"^\.(?P<name>.+)\.partial-(?P<pid>\d+)$")


# ------------------------------------------------------------------------ small pieces


def sha256_file(path: Path) -> str:
    """SHA-256 of a file's bytes (hex)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def now_iso() -> str:
    """The time now, UTC, to the second (ISO 8601)."""
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def _pid_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True  # someone else's process: leave its folder alone
    return True


def remove_stale_partials(parent: Path) -> list[Path]:
    """Remove the ``.<name>.partial-<pid>`` folders and files of processes that have died.

    A run killed hard (SIGKILL, a power cut) cannot clean up after itself; the next run in
    the same folder does. A partial folder of a living process is left alone.

    Returns
    -------
    list of Path
        What was removed.
    """
    removed = []
    try:
        entries = list(Path(parent).iterdir())
    except OSError:
        return removed
    for p in entries:
        m = _PARTIAL.match(p.name)
        if m is None or _pid_alive(int(m["pid"])):
            continue
        try:
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p)
            else:
                p.unlink()
            removed.append(p)
        except OSError:
            pass
    return removed


def partial_name(path: Path) -> Path:
    """The hidden temporary name a file or folder is written under before its rename."""
    return path.with_name(f".{path.name}.partial-{os.getpid()}")


def write_text_atomic(path: Path, text: str) -> None:
    """Write a text file under a temporary name and rename it (never half-written)."""
    tmp = partial_name(path)
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def inside(folder: Path, name: str | os.PathLike, what: str) -> Path:
    """``folder / name``, refused if it leaves the folder (``..``, absolute, a symlink out).

    Raises
    ------
    RunError
        If the path is absolute or resolves outside ``folder``.
    """
    text = str(name)
    if not text or "\x00" in text:
        raise RunError(f"{folder / MANIFEST}: {what}: {text!r} is not a file name")
    candidate = Path(text)
    if candidate.is_absolute() or candidate.drive:
        raise RunError(f"{folder / MANIFEST}: {what}: {text!r} is an absolute path; a run "
                       "folder names only its own files (relative paths inside it)")
    root = folder.resolve()
    resolved = (root / candidate).resolve()
    if not resolved.is_relative_to(root):
        raise RunError(f"{folder / MANIFEST}: {what}: {text!r} leaves the run folder; a run "
                       "folder names only its own files")
    return resolved


def write_columns_csv(path: Path, columns: dict[str, np.ndarray]) -> None:
    """Write equal-length columns of numbers as CSV: a header of their names, then each row
    to 7 significant digits (numpy's writer: four times faster than pandas' for this)."""
    names = list(columns)
    table = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    np.savetxt(path, table, fmt="%.7g", delimiter=",", header=",".join(names), comments="")


def read_json(path: Path) -> dict:
    """A JSON object from a file of the run folder, one line of RunError if it is not one."""
    try:
        size = path.stat().st_size
        if size > MAX_JSON_BYTES:
            raise RunError(f"{path}: {size / 1e6:.0f} MB; expected a run's JSON file "
                           f"(at most {MAX_JSON_BYTES / 1e6:.0f} MB)")
        data = json.loads(path.read_bytes().decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise RunError(f"{path}: not UTF-8 text (byte {exc.start}); expected the JSON file "
                       "campaign wrote") from None
    except json.JSONDecodeError as exc:
        raise RunError(f"{path}:{exc.lineno}: not valid JSON ({exc.msg})") from None
    except RecursionError:
        raise RunError(f"{path}: nested too deeply; expected the JSON file campaign wrote") from None
    except OSError as exc:
        raise RunError(f"{path}: cannot read it ({exc.strerror or exc})") from None
    if not isinstance(data, dict):
        raise RunError(f"{path}: expected a JSON object, found a {type(data).__name__}")
    return data


def _is_int(x) -> bool:
    return isinstance(x, int) and not isinstance(x, bool)


# ------------------------------------------------------------------------ writing


def default_run_folder(plan_path: str | Path, runs_root: str | Path = "runs") -> Path:
    """``runs/<plan name>-<YYYYmmdd-HHMMSS>``, with a suffix if that exists already."""
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    base = Path(runs_root) / f"{Path(plan_path).stem}-{stamp}"
    folder, n = base, 1
    while folder.exists():
        n += 1
        folder = base.with_name(f"{base.name}-{n}")
    return folder


def create_folder(folder: Path, write: Callable[[Path], None]) -> None:
    """Make ``folder`` complete or not at all: ``write(tmp)`` fills a hidden temporary folder
    that is renamed to ``folder`` at the end, and removed if anything fails or interrupts.

    Stale temporary folders of dead processes beside it are removed first.

    Raises
    ------
    RunError
        If the folder exists (never overwritten), or the disk refuses.
    """
    if folder.exists():
        raise RunError(f"{folder}: the run folder exists already; runs are never overwritten, "
                       "choose another --out")
    try:
        folder.parent.mkdir(parents=True, exist_ok=True)
        remove_stale_partials(folder.parent)
        tmp = partial_name(folder)
        if tmp.exists():
            shutil.rmtree(tmp)
        tmp.mkdir()
    except OSError as exc:
        raise RunError(f"{folder}: cannot create the run folder ({exc.strerror or exc})") from None
    try:
        write(tmp)
        if folder.exists():
            raise RunError(f"{folder}: appeared while the run was written; not overwritten")
        tmp.rename(folder)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise RunError(f"{folder}: cannot write the run folder ({exc.strerror or exc}); "
                       "nothing was kept") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _leading_ups(parts: tuple[str, ...]) -> int:
    n = 0
    for p in parts:
        if p != "..":
            break
        n += 1
    return n


def copy_inputs(tmp: Path, plan_dir: Path,
                files: Iterable[tuple[str, Path]]) -> tuple[str, list[dict]]:
    """Copy the files the plan names into ``inputs/``, at their place relative to the plan.

    ``files`` are ``(name as the plan gives it, file on disk)``. The plan's own folder is
    mirrored as ``inputs/<the plan folder's last names>``, as deep as the plan's ``..`` need,
    so that each name resolves from the mirror to its copy (``campaign run RUN_DIR``).
    Absolute names are recorded by their path and checksum only.

    Returns
    -------
    mirror : str
        The mirror of the plan's folder, relative to the run folder (``inputs`` mostly).
    entries : list of dict
        One per file: ``declared`` (the plan's name), ``file`` (where it was read), ``copy``
        (relative to the run folder, or None) and ``sha256``.
    """
    files = list(files)
    normal = {d: PurePosixPath(os.path.normpath(str(d).replace("\\", "/"))) for d, _ in files}
    plan_parts = plan_dir.resolve().parts[1:]
    depth = min(len(plan_parts), max(
        (_leading_ups(p.parts) for p in normal.values() if not p.is_absolute()), default=0))
    anchor = list(plan_parts[len(plan_parts) - depth:]) if depth else []
    entries, seen = [], set()
    for declared, source in files:
        p = normal[declared]
        copy = None
        if not p.is_absolute() and _leading_ups(p.parts) <= depth:
            parts = list(anchor)
            for part in p.parts:
                if part == "..":
                    parts.pop()
                else:
                    parts.append(part)
            copy = str(PurePosixPath(INPUTS, *parts))
            target = tmp / copy
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target)
        if (str(source), copy) in seen:
            continue
        seen.add((str(source), copy))
        entries.append({"declared": str(declared), "file": str(source), "copy": copy,
                        "sha256": sha256_file(source)})
    return str(PurePosixPath(INPUTS, *anchor)), entries


# ------------------------------------------------------------------------ reading


@dataclass
class Trace:
    """One test's record read back: time [s] and the signals present, per unit."""

    time_s: np.ndarray
    signals: dict[str, np.ndarray]

    def get(self, name):
        return self.signals.get(name)

    @property
    def fs_hz(self) -> float:
        return 1.0 / float(np.median(np.diff(self.time_s)))


def read_trace(path: Path) -> Trace:
    """Read a ``trace.csv``: ``time_s`` and ``<signal>_pu`` columns of numbers.

    Raises
    ------
    RunError
        If the file is missing, not a table of numbers, or has no increasing ``time_s``.
    """
    import pandas as pd

    try:
        table = pd.read_csv(path)
    except FileNotFoundError:
        raise RunError(f"{path}: no such trace (the run folder is incomplete)") from None
    except (OSError, ValueError, UnicodeDecodeError, pd.errors.ParserError) as exc:
        raise RunError(f"{path}: cannot read the trace ({' '.join(str(exc).split())})") from None
    if "time_s" not in table.columns or len(table) < 2:
        raise RunError(f"{path}: expected a time_s column and at least 2 rows")
    columns = ["time_s"] + [c for c in table.columns if str(c).endswith("_pu")]
    try:
        values = {c: table[c].to_numpy(dtype=float) for c in columns}
    except (ValueError, TypeError):
        bad = next(c for c in columns if not pd.api.types.is_numeric_dtype(table[c]))
        raise RunError(f"{path}: column {bad!r} holds text; expected numbers") from None
    t = values.pop("time_s")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise RunError(f"{path}: time_s must be finite and increasing")
    return Trace(t, {c[:-3]: v for c, v in values.items()})


@dataclass
class RunFolder:
    """A run folder read back and checked: its manifest, plan, results (and validation).

    Attributes
    ----------
    folder : Path
    manifest, results : dict
    plan : campaign.plan.Plan
        The run's own ``plan.yaml``.
    validation : dict or None
        ``validation.json`` when ``campaign validate`` has run.
    warnings : list of str
        What the checks found that does not stop the reading (a file edited after the run).
    """

    folder: Path
    manifest: dict
    results: dict
    plan: object
    validation: dict | None = None
    warnings: list[str] = field(default_factory=list)
    _traces: dict = field(default_factory=dict)

    @property
    def source(self) -> str:
        return self.manifest["source"]

    @property
    def test_numbers(self) -> list[int]:
        """The run's tests, in the plan's order."""
        done = {int(n) for n in self.results["tests"]}
        return [t.number for t in self.plan.tests if t.number in done]

    def result(self, number: int) -> dict:
        return self.results["tests"][str(number)]

    def entry(self, number: int) -> dict:
        """The manifest's entry of a test (initial conditions, trace path)."""
        for e in self.manifest["tests"]:
            if e["number"] == number:
                return e
        return {}

    def path(self, name: str, what: str) -> Path:
        """A file of the run folder by its relative name (never outside the folder)."""
        return inside(self.folder, name, what)

    def trace(self, number: int) -> Trace:
        """The test's trace (read once, checked against the manifest's checksum)."""
        if number not in self._traces:
            e = self.entry(number)
            if not e:
                raise RunError(f"{self.folder / MANIFEST}: tests: no entry for test #{number}; "
                               "the run folder is incomplete")
            path = self.path(e["trace"], f"tests[#{number}].trace")
            self._check(path, e.get("sha256"), f"the trace of test #{number}")
            self._traces[number] = read_trace(path)
        return self._traces[number]

    def _check(self, path: Path, sha: str | None, what: str) -> None:
        if sha is None or not path.is_file():
            return
        if sha256_file(path) != sha:
            self.warnings.append(
                f"{path}: edited after the run ({what}: its SHA-256 differs from the manifest's)")

    @property
    def input_dir(self) -> Path:
        """The mirror of the plan's folder under ``inputs/`` (where its files were copied)."""
        return self.path(self.manifest.get("input_folder") or INPUTS, "input_folder")


def _check_manifest(path: Path, manifest: dict) -> None:
    def bad(key: str, what: str):
        raise RunError(f"{path}: {key}: {what}; expected the manifest `campaign run` wrote")

    if manifest.get("source") not in ("sim", "bench"):
        bad("source", f"{manifest.get('source')!r}, not 'sim' or 'bench'")
    plan = manifest.get("plan")
    if not isinstance(plan, dict) or not isinstance(plan.get("sha256"), str):
        bad("plan", "missing or without its sha256")
    tests = manifest.get("tests")
    if not isinstance(tests, list) or not tests:
        bad("tests", "missing or not a list of tests")
    seen = set()
    for i, e in enumerate(tests):
        if not isinstance(e, dict):
            bad(f"tests[{i}]", f"a {type(e).__name__}, not an object")
        if not _is_int(e.get("number")) or e["number"] < 1:
            bad(f"tests[{i}].number", f"{e.get('number')!r} is not a test number")
        if e["number"] in seen:
            bad(f"tests[{i}].number", f"test #{e['number']} appears twice")
        seen.add(e["number"])
        if not isinstance(e.get("trace"), str):
            bad(f"tests[{i}].trace", "missing; expected the trace's file name")
        for key in ("sha256",):
            if e.get(key) is not None and not isinstance(e[key], str):
                bad(f"tests[{i}].{key}", "not a string")
        for key in ("initial_conditions",):
            if e.get(key) is not None and not isinstance(e[key], dict):
                bad(f"tests[{i}].{key}", "not an object")
        if e.get("notes") is not None and not (
                isinstance(e["notes"], list) and all(isinstance(n, str) for n in e["notes"])):
            bad(f"tests[{i}].notes", "not a list of strings")
    for key in ("inputs", "reports"):
        if manifest.get(key) is not None and not (
                isinstance(manifest[key], list) and all(isinstance(x, dict) for x in manifest[key])):
            bad(key, "not a list of objects")


def _check_results(path: Path, results: dict, plan, manifest: dict) -> None:
    def bad(key: str, what: str):
        raise RunError(f"{path}: {key}: {what}; expected the results `campaign run` wrote")

    tests = results.get("tests")
    if not isinstance(tests, dict) or not tests:
        bad("tests", "missing, empty or not an object")
    numbers = {t.number for t in plan.tests}
    in_manifest = {e["number"] for e in manifest["tests"]}
    for key, res in tests.items():
        if not key.isdigit() or int(key) not in numbers:
            bad(f"tests.{key}", f"test {key!r} is not in the run's {PLAN_COPY}")
        if int(key) not in in_manifest:
            bad(f"tests.{key}", f"test #{key} has no entry in {MANIFEST}")
        if not isinstance(res, dict):
            bad(f"tests.{key}", f"{'null' if res is None else type(res).__name__}, not an object")
        for sub, kind in (("figures", dict), ("expectations", list), ("observations", list)):
            if res.get(sub) is not None and not isinstance(res[sub], kind):
                bad(f"tests.{key}.{sub}", f"not a{'n object' if kind is dict else ' list'}")
        for j, e in enumerate(res.get("expectations") or []):
            if not isinstance(e, dict) or not isinstance(e.get("verdict"), str):
                bad(f"tests.{key}.expectations[{j}]", "not an expectation with its verdict")


def open_run(run_dir: str | Path, *, results: bool = True) -> RunFolder:
    """Read a run folder and check it.

    Parameters
    ----------
    run_dir : path
        The folder ``campaign run`` wrote.
    results : bool
        Read and check ``results.json`` too (the report needs it; a re-run does not).

    Raises
    ------
    RunError
        The folder does not exist or is not a run folder, a file is malformed (names the
        file and the key), or a path it names leaves the folder.
    PlanError
        The run's ``plan.yaml`` is not a valid plan.
    """
    from .plan import load_plan

    folder = Path(run_dir)
    if not folder.is_dir():
        raise RunError(f"{folder}: no such run folder")
    needed = REQUIRED if results else (MANIFEST, PLAN_COPY)
    missing = [name for name in needed if not (folder / name).is_file()]
    if missing:
        raise RunError(f"{folder}: not a run folder (no {', '.join(missing)}); expected the "
                       "folder `campaign run` wrote")
    manifest = read_json(folder / MANIFEST)
    _check_manifest(folder / MANIFEST, manifest)
    run = RunFolder(folder, manifest, {}, None)
    plan_path = folder / PLAN_COPY
    run._check(plan_path, manifest["plan"]["sha256"], "the plan as run")
    plan = load_plan(plan_path)
    run.plan = plan
    numbers = {t.number for t in plan.tests}
    for e in manifest["tests"]:
        if e["number"] not in numbers:
            raise RunError(f"{folder / MANIFEST}: tests: test #{e['number']} is not in the "
                           f"run's {PLAN_COPY}")
        inside(folder, e["trace"], f"tests[#{e['number']}].trace")
    if results:
        run.results = read_json(folder / RESULTS)
        _check_results(folder / RESULTS, run.results, plan, manifest)
        run._check(folder / RESULTS, manifest.get("results_sha256"), "the analysis")
    if (folder / VALIDATION).is_file():
        run.validation = read_json(folder / VALIDATION)
        _check_validation(folder / VALIDATION, run.validation, numbers)
        run._check(folder / VALIDATION, (manifest.get("validation") or {}).get("sha256"),
                   "the validation")
    return run


def _check_validation(path: Path, v: dict, numbers: set) -> None:
    def bad(key: str, what: str):
        raise RunError(f"{path}: {key}: {what}; expected what `campaign validate` wrote")

    tests = v.get("tests")
    if not isinstance(tests, list) or not all(_is_int(n) and n in numbers for n in tests):
        bad("tests", "not a list of the plan's test numbers")
    if not isinstance(v.get("verdict"), str):
        bad("verdict", "missing")
    for key, kind in (("causes", list), ("nrmse", dict), ("ranking", list),
                      ("findings", list), ("warnings", list), ("comparison", dict),
                      ("figures", dict), ("calibration", dict)):
        if v.get(key) is not None and not isinstance(v[key], kind):
            bad(key, f"not a{'n object' if kind is dict else ' list'}")


def guard_read(run: RunFolder, what: str):
    """A context manager: a structural error met while using a run's JSON files (a key
    missing, a value of the wrong type) becomes one line naming the file, and whether it
    was edited after the run."""
    from contextlib import contextmanager

    @contextmanager
    def guard():
        try:
            yield
        except CampaignError:
            raise
        except (KeyError, TypeError, AttributeError, IndexError, ValueError) as exc:
            edited = [w for w in run.warnings if "edited after the run" in w]
            hint = f" ({edited[0]})" if edited else ""
            detail = " ".join(str(exc).split()) or type(exc).__name__
            raise RunError(f"{run.folder}: {what}: the run's files do not hold what campaign "
                           f"wrote ({type(exc).__name__}: {detail}){hint}") from None
    return guard()


# ------------------------------------------------------------------------ updating


def update_manifest(folder: Path, change: Callable[[dict], None]) -> dict:
    """Read the manifest, apply ``change`` to it, write it back atomically."""
    manifest = read_json(folder / MANIFEST)
    change(manifest)
    write_text_atomic(folder / MANIFEST, json.dumps(manifest, indent=2, default=str) + "\n")
    return manifest


def _numbered(folder: Path) -> int:
    k = 1
    while (folder / f"validation-{k}.json").exists() or (folder / f"validation-{k}").exists():
        k += 1
    return k


def keep_earlier_validation(folder: Path) -> str | None:
    """Move ``validation.json`` and its overlays aside as ``validation-<k>`` (never lost).

    Returns
    -------
    str or None
        What was kept, for the user (None if there was no earlier validation).
    """
    current = folder / VALIDATION
    if not current.exists():
        return None
    k = _numbered(folder)
    try:
        earlier = json.loads(current.read_text(encoding="utf-8"))
        tests = ", ".join(f"#{n}" for n in earlier.get("tests", []))
        desc = f"tests {tests}, verdict {earlier.get('verdict')}, {earlier.get('created', 'undated')}"
    except (OSError, ValueError, AttributeError, TypeError):
        desc = "unreadable"
    os.replace(current, folder / f"validation-{k}.json")
    if (folder / "validation").is_dir():
        os.replace(folder / "validation", folder / f"validation-{k}")
    return f"{VALIDATION} ({desc}) kept as validation-{k}.json"


# ------------------------------------------------------------------------ reports


def report_inputs(folder: Path) -> dict:
    """The checksums of what a report is made from (results, validation, plan, discussion)."""
    out = {}
    for name in (RESULTS, VALIDATION, PLAN_COPY, "discussion.md"):
        p = folder / name
        out[name] = sha256_file(p) if p.is_file() else None
    return out


def _report_key(folder: Path, pdf: Path) -> str:
    pdf = pdf.resolve()
    root = folder.resolve()
    return str(pdf.relative_to(root)) if pdf.is_relative_to(root) else str(pdf)


def stale_reports(run: RunFolder) -> list[str]:
    """The reports recorded in the manifest that were made from other inputs than the
    folder holds now (a validation replaced, the discussion edited...)."""
    now = report_inputs(run.folder)
    out = []
    for r in run.manifest.get("reports") or []:
        made = r.get("made_from") or {}
        changed = [k for k, v in now.items() if made.get(k) != v]
        if changed:
            out.append(f"{r.get('pdf')} (made {r.get('created', '?')}) is stale: "
                       f"{', '.join(changed)} changed since")
    return out


def mark_stale_reports(folder: Path) -> list[str]:
    """Record in the manifest which of its reports are stale; returns their descriptions."""
    now = report_inputs(folder)
    lines = []

    def change(m):
        for r in m.get("reports") or []:
            made = r.get("made_from") or {}
            changed = [k for k, v in now.items() if made.get(k) != v]
            r["stale"] = bool(changed)
            r["changed_since"] = changed
            if changed:
                lines.append(f"{r.get('pdf')} is now stale ({', '.join(changed)} changed)")
    update_manifest(folder, change)
    return lines


def own_file(run: RunFolder, path: Path) -> bool:
    """Whether ``path`` is a file the tool wrote for this run and that nobody changed since."""
    if not path.is_file():
        return False
    key = _report_key(run.folder, path)
    sha = None
    for r in run.manifest.get("reports") or []:
        for kind in ("pdf", "html"):
            if r.get(kind) == key:
                sha = r.get(f"{kind}_sha256")
    return sha is not None and sha256_file(path) == sha


ASSETS_MARK = ".campaign-figures"
"""A file in a kept report's figure folder: the tool made that folder and may replace it."""


def own_assets(path: Path) -> bool:
    """Whether a figure folder is one the tool made (its mark, and only figures in it)."""
    if not (path / ASSETS_MARK).is_file():
        return False
    return all(p.name == ASSETS_MARK or (p.is_file() and p.suffix in (".svg", ".png"))
               for p in path.iterdir())


def record_report(folder: Path, pdf: Path, html: Path | None) -> None:
    """Record a report just written in the manifest (what it was made from, its checksum)."""
    entry = {
        "pdf": _report_key(folder, pdf),
        "pdf_sha256": sha256_file(pdf),
        "html": None if html is None else _report_key(folder, html),
        "html_sha256": None if html is None else sha256_file(html),
        "created": now_iso(),
        "made_from": report_inputs(folder),
        "stale": False,
    }

    def change(m):
        reports = [r for r in (m.get("reports") or []) if r.get("pdf") != entry["pdf"]]
        m["reports"] = reports + [entry]
    update_manifest(folder, change)
