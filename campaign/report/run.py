"""A run folder as the report reads it: manifest, plan, results, traces (and validation).

The layout is the runner's (:mod:`campaign.runner`): ``manifest.json``, ``plan.yaml``,
``results.json`` and ``tests/<N>/trace.csv`` with ``time_s`` and ``<signal>_pu`` columns. A
bench run has the same layout with only the recorded signals. ``validation.json``, when it
exists, feeds the validation chapter.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import CampaignError
from .errors import ReportError

REQUIRED = ("manifest.json", "plan.yaml", "results.json")


@dataclass
class Trace:
    """One test's record: time [s] and the signals present, per unit."""

    time_s: np.ndarray
    signals: dict[str, np.ndarray]

    def get(self, name):
        return self.signals.get(name)

    @property
    def fs_hz(self) -> float:
        return 1.0 / float(np.median(np.diff(self.time_s)))


@dataclass
class RunFolder:
    """What the report needs from a run folder."""

    folder: Path
    manifest: dict
    results: dict
    plan: object
    validation: dict | None = None
    _traces: dict = field(default_factory=dict)

    @property
    def source(self) -> str:
        return self.results.get("source") or self.manifest.get("source") or "sim"

    @property
    def test_numbers(self) -> list[int]:
        """The run's tests, in the plan's order."""
        done = {int(n) for n in self.results.get("tests", {})}
        return [t.number for t in self.plan.tests if t.number in done]

    def result(self, number: int) -> dict:
        return self.results["tests"][str(number)]

    def entry(self, number: int) -> dict:
        """The manifest's entry of a test (initial conditions, trace path)."""
        for e in self.manifest.get("tests", []):
            if int(e.get("number", -1)) == number:
                return e
        return {}

    def trace(self, number: int) -> Trace:
        """The test's trace (read once)."""
        if number not in self._traces:
            rel = self.entry(number).get("trace") or f"tests/{number}/trace.csv"
            self._traces[number] = read_trace(self.folder / rel)
        return self._traces[number]


def read_trace(path: Path) -> Trace:
    """Read a ``trace.csv``: ``time_s`` and ``<signal>_pu`` columns.

    Raises
    ------
    ReportError
        If the file is missing or has no ``time_s`` column.
    """
    import pandas as pd

    try:
        table = pd.read_csv(path)
    except FileNotFoundError:
        raise ReportError(f"{path}: no such trace (the run folder is incomplete)") from None
    except (OSError, ValueError) as exc:
        raise ReportError(f"{path}: cannot read the trace ({exc})") from None
    if "time_s" not in table.columns or len(table) < 2:
        raise ReportError(f"{path}: expected a time_s column and at least 2 rows")
    signals = {c[:-3]: table[c].to_numpy(dtype=float) for c in table.columns
               if c.endswith("_pu")}
    return Trace(table["time_s"].to_numpy(dtype=float), signals)


def _json(path: Path) -> dict:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ReportError(f"{path}:{exc.lineno}: not valid JSON ({exc.msg})") from None
    except OSError as exc:
        raise ReportError(f"{path}: cannot read it ({exc.strerror})") from None
    if not isinstance(data, dict):
        raise ReportError(f"{path}: expected a JSON object")
    return data


def load_run(run_dir: str | Path) -> RunFolder:
    """Read a run folder.

    Raises
    ------
    ReportError
        If the folder does not exist, is not a run folder (a file is missing), or its files
        are not valid.
    """
    from ..plan import load_plan

    folder = Path(run_dir)
    if not folder.is_dir():
        raise ReportError(f"{folder}: no such run folder")
    missing = [name for name in REQUIRED if not (folder / name).is_file()]
    if missing:
        raise ReportError(f"{folder}: not a run folder (no {', '.join(missing)}); expected the "
                          "folder `campaign run` wrote")
    manifest = _json(folder / "manifest.json")
    results = _json(folder / "results.json")
    if not isinstance(results.get("tests"), dict) or not results["tests"]:
        raise ReportError(f"{folder / 'results.json'}: no tests in it")
    try:
        plan = load_plan(folder / "plan.yaml")
    except CampaignError as exc:
        raise ReportError(f"{folder / 'plan.yaml'}: the run's plan is not valid ({exc})") from None
    unknown = [n for n in results["tests"] if not n.isdigit() or
               int(n) not in {t.number for t in plan.tests}]
    if unknown:
        raise ReportError(f"{folder / 'results.json'}: test(s) {', '.join(unknown)} are not in "
                          "the run's plan.yaml")
    validation = None
    if (folder / "validation.json").is_file():
        validation = _json(folder / "validation.json")
    return RunFolder(folder, manifest, results, plan, validation)
