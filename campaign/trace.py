"""One test's record: :class:`Trace`, with its one CSV writer and reader.

A trace is the time and the per-unit signals by their bench names (:mod:`campaign.signals`),
whether simulated (:class:`campaign.simulator.SimulationResult`), imported from the bench
(:class:`campaign.bench.BenchTrace`) or read back from a run folder (:func:`read_trace`). Its
file is CSV: a ``time_s`` column, then each signal as ``<name>_pu``
(:func:`campaign.signals.column`), every number to 7 significant digits.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import RunError
from .signals import column, name_of


@dataclass(frozen=True)
class Trace:
    """One test's record.

    Attributes
    ----------
    time_s : ndarray
        Time from the start of the record [s].
    signals : dict of ndarray
        The signals by their bench names (keys of :data:`campaign.signals.NAMES`), per unit on
        the plan's bases; a signal not recorded is absent.
    start_s : float or None
        Time of the disturbance [s]; None when not known (a file read alone).
    test_number : int or None
        The test's number.
    stop_time_s : float or None
        When a closed-loop disturbance was stopped at a frequency limit [s].
    notes : list of str
        How the trace was made (read, aligned, converted).
    """

    time_s: np.ndarray
    signals: dict[str, np.ndarray]
    start_s: float | None = None
    test_number: int | None = None
    stop_time_s: float | None = None
    notes: list[str] = field(default_factory=list)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]

    def get(self, name: str):
        """A signal, or None when the trace has none of that name."""
        return self.signals.get(name)

    @property
    def fs_hz(self) -> float:
        """Sample rate [Hz] (of the median step)."""
        return 1.0 / float(np.median(np.diff(self.time_s)))

    def columns(self) -> dict[str, np.ndarray]:
        """The trace's file columns: ``time_s``, then each signal as ``<name>_pu``."""
        out = {"time_s": self.time_s}
        out.update({column(k): v for k, v in self.signals.items()})
        return out

    def to_pandas(self):
        """The trace as a table: ``time_s`` and each signal with its unit (``gate_pu``...)."""
        import pandas as pd

        return pd.DataFrame(self.columns())

    def write_csv(self, path: Path) -> None:
        """Write the trace's file (see the module)."""
        write_columns_csv(path, self.columns())


def write_columns_csv(path: Path, columns: dict[str, np.ndarray]) -> None:
    """Write equal-length columns of numbers as CSV: a header of their names, then each row
    to 7 significant digits (numpy's writer: four times faster than pandas' for this)."""
    names = list(columns)
    table = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    np.savetxt(path, table, fmt="%.7g", delimiter=",", header=",".join(names), comments="")


def read_trace(path: Path, *, start_s: float | None = None,
               test_number: int | None = None) -> Trace:
    """Read a trace's file: ``time_s`` and ``<signal>_pu`` columns of numbers.

    ``start_s`` and ``test_number``, which the file does not hold, are the trace's.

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
    columns = ["time_s"] + [c for c in table.columns if name_of(str(c)) is not None]
    try:
        values = {c: table[c].to_numpy(dtype=float) for c in columns}
    except (ValueError, TypeError):
        bad = next(c for c in columns if not pd.api.types.is_numeric_dtype(table[c]))
        raise RunError(f"{path}: column {bad!r} holds text; expected numbers") from None
    t = values.pop("time_s")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise RunError(f"{path}: time_s must be finite and increasing")
    return Trace(t, {name_of(c): v for c, v in values.items()}, start_s=start_s,
                 test_number=test_number)
