"""A run folder read back and checked: its manifest, plan, results, validation and traces."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..analysis.records import TestResult
from ..errors import CampaignError, RunError
from ..results_io import from_json
from ..trace import Trace, read_trace
from .checks import _check_manifest, _check_results, _check_validation
from .files import (
    INPUTS,
    MANIFEST,
    PLAN_COPY,
    REQUIRED,
    RESULTS,
    VALIDATION,
    inside,
    read_json,
    sha256_file,
)


@dataclass
class RunFolder:
    """A run folder read back and checked: its manifest, plan, results (and validation).

    Attributes
    ----------
    folder : Path
    manifest, results : dict
        ``manifest.json`` and ``results.json`` as read (checked); :meth:`analysis` gives a
        test's results typed.
    plan : campaign.plan.Plan
        The run's own ``plan.yaml``.
    validation : dict or None
        ``validation.json`` as read (checked) when ``campaign validate`` has run;
        :func:`campaign.results_io.from_json` types it
        (:class:`~campaign.validation.records.Validation`).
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
    _analyses: dict | None = None

    @property
    def source(self) -> str:
        return self.manifest["source"]

    @property
    def test_numbers(self) -> list[int]:
        """The run's tests, in the plan's order."""
        done = {int(n) for n in self.results["tests"]}
        return [t.number for t in self.plan.tests if t.number in done]

    def result(self, number: int) -> dict:
        """The test's results as ``results.json`` holds them (a JSON object)."""
        return self.results["tests"][str(number)]

    def analysis(self, number: int) -> TestResult:
        """The test's results, typed (every test's read at the first call).

        Raises
        ------
        RecordError
            ``results.json`` does not hold the records campaign writes (the key and what is
            wrong; :func:`guard_read` makes it one line naming the folder).
        """
        if self._analyses is None:
            self._analyses = {int(n): from_json(TestResult, res)
                              for n, res in self.results["tests"].items()}
        return self._analyses[number]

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
            self._traces[number] = read_trace(path, start_s=self.plan.test(number).start_s,
                                              test_number=number)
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
    from ..plan import load_plan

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
