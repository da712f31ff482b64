"""A recording as read from its file, before any mapping to the model's signals.

:func:`read_recording` chooses the reader by the format (from the plan or the file's
extension) and returns a :class:`RawRecording`: one time base, the file's channels by their
names and the units the file declares. The checks every format shares (the time base, the
file's kind) live here; each reader raises :class:`~campaign.errors.RecordingError` with one
line naming the file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import RecordingError

FORMATS = ("csv", "comtrade", "mat")
EXTENSIONS = {
    ".csv": "csv",
    ".tsv": "csv",
    ".txt": "csv",
    ".cfg": "comtrade",
    ".dat": "comtrade",
    ".cff": "comtrade",
    ".mat": "mat",
}
GAP_FACTOR = 1.5
"""A time step longer than this many times the median step is a gap."""


@dataclass(frozen=True)
class RawRecording:
    """A recording on one time base, by the file's channel names.

    Attributes
    ----------
    path : Path
        The file read (the ``.cfg`` of a COMTRADE pair).
    format : str
        ``'csv'``, ``'comtrade'`` or ``'mat'``.
    time_s : ndarray
        Time of the file [s], strictly increasing, without gaps.
    channels : dict of ndarray
        Every channel but the time, by its name in the file, in the file's units (COMTRADE:
        primary values).
    units : dict
        The unit each channel declares in the file (CSV unit row or ``[unit]`` in the
        header, COMTRADE ``uu``), or None.
    trigger_time_s : float or None
        The recorder's trigger on ``time_s`` [s] (COMTRADE), or None.
    notes : list of str
        What the reader did that a reader of the results should know (resampling...).
    """

    path: Path
    format: str
    time_s: np.ndarray
    channels: dict[str, np.ndarray]
    units: dict[str, str | None]
    trigger_time_s: float | None
    notes: list[str] = field(default_factory=list)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.channels[name]


def format_of(path: Path, format: str | None = None) -> str:
    """The recording format: ``format`` if given, else from the extension."""
    if format is not None:
        if format not in FORMATS:
            raise RecordingError(
                f"{path}: unknown recording format {format!r}; expected one of {', '.join(FORMATS)}"
            )
        return format
    ext = path.suffix.lower()
    if ext not in EXTENSIONS:
        raise RecordingError(
            f"{path}: cannot tell the format from the extension {ext or '(none)'!r} "
            f"(known: {', '.join(EXTENSIONS)}); give the recording's format (csv, comtrade, mat)"
        )
    return EXTENSIONS[ext]


def read_recording(path, format: str | None = None, time_channel: str | None = None) -> RawRecording:
    """Read a bench or site recording onto one time base.

    Parameters
    ----------
    path : str or Path
        The file: ``.csv``/``.tsv``/``.txt`` (CSV), ``.cfg``/``.dat``/``.cff`` (COMTRADE; for
        a ``.dat`` the ``.cfg`` beside it is read) or ``.mat`` (MATLAB v5 or v7.3).
    format : {'csv', 'comtrade', 'mat'}, optional
        The format; from the extension if absent.
    time_channel : str, optional
        Name of the time channel [s] (CSV column, MAT variable, ``var[1]`` for the first
        row of a matrix); found by its name (``time``, ``time_s``, ``t``...) if absent.
        COMTRADE has its own time (sample rates or timestamps) and ignores it.

    Raises
    ------
    RecordingError
        One line naming the file and the problem: missing or empty file, a file that is not
        what its format says, a corrupt header, a time base that goes back, repeats or has
        gaps, a missing time channel.
    """
    path = Path(path)
    if not path.exists():
        raise RecordingError(f"{path}: recording file not found")
    fmt = format_of(path, format)
    if fmt == "comtrade":
        from .comtrade import read_comtrade

        raw = read_comtrade(path)
    else:
        check_file(path)
        if fmt == "csv":
            from .csv import read_csv

            raw = read_csv(path, time_channel)
        else:
            from .mat import read_mat

            raw = read_mat(path, time_channel)
    return raw


# ----------------------------------------------------------------- shared checks


def check_file(path: Path, what: str = "recording") -> None:
    """Raise unless ``path`` is an existing, non-empty file."""
    if not path.exists():
        raise RecordingError(f"{path}: {what} file not found")
    if path.is_dir():
        raise RecordingError(f"{path}: is a folder, not a {what} file")
    if path.stat().st_size == 0:
        raise RecordingError(f"{path}: the file is empty (0 bytes)")


_MAGIC = (
    (b"\x89PNG", "a PNG image"),
    (b"%PDF", "a PDF document"),
    (b"PK\x03\x04", "a ZIP archive (an .xlsx workbook?)"),
    (b"\xd0\xcf\x11\xe0", "an OLE document (an .xls workbook?)"),
    (b"\xff\xd8\xff", "a JPEG image"),
    (b"GIF8", "a GIF image"),
    (b"\x1f\x8b", "a gzip archive"),
    (b"MATLAB", "a MATLAB MAT-file"),
    (b"\x89HDF", "an HDF5 file"),
)


def describe_content(head: bytes) -> str:
    """What the first bytes of a file look like: ``'text'``, a known kind, or ``'binary data'``."""
    for magic, kind in _MAGIC:
        if head.startswith(magic):
            return kind
    if len(head) >= 516 and head[512:516] == b"\x89HDF":
        return "an HDF5 file"
    if b"\x00" in head:
        return "binary data"
    try:
        head.decode("utf-8")
    except UnicodeDecodeError as err:
        if err.start < len(head) - 4:  # not just a character cut at the end of the block
            controls = sum(c < 9 or 13 < c < 32 for c in head)
            if controls > len(head) // 100:
                return "binary data"
    return "text"


def check_time(path: Path, time_s: np.ndarray, what: str = "time") -> None:
    """Raise unless ``time_s`` is finite, strictly increasing and without gaps.

    Samples are named 1-based (the first sample is sample 1).
    """
    t = np.asarray(time_s, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise RecordingError(f"{path}: {what} has {t.size} sample(s); a recording needs at least 2")
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise RecordingError(
            f"{path}: {what} is not a number at sample {bad[0] + 1}"
            + (f" (after t = {t[bad[0] - 1]:.6g} s)" if bad[0] > 0 else "")
            + (f" and {bad.size - 1} more sample(s)" if bad.size > 1 else "")
        )
    dt = np.diff(t)
    back = np.flatnonzero(dt < 0)
    if back.size:
        i = back[0] + 1
        raise RecordingError(
            f"{path}: {what} is not monotonic: it goes back at sample {i + 1} "
            f"(t = {t[i]:.6g} s after {t[i - 1]:.6g} s)"
            + (f", and {back.size - 1} more time(s)" if back.size > 1 else "")
        )
    same = np.flatnonzero(dt == 0)
    if same.size:
        i = same[0] + 1
        raise RecordingError(
            f"{path}: {what} is duplicated: sample {i + 1} repeats t = {t[i]:.6g} s"
            + (f", and {same.size - 1} more duplicate(s)" if same.size > 1 else "")
        )
    step = float(np.median(dt))
    gaps = np.flatnonzero(dt > GAP_FACTOR * step)
    if gaps.size:
        i = gaps[0]
        raise RecordingError(
            f"{path}: {what} has a gap of {dt[i]:.6g} s after t = {t[i]:.6g} s "
            f"(sample {i + 1}; the median step is {step:.6g} s)"
            + (f", and {gaps.size - 1} more gap(s)" if gaps.size > 1 else "")
        )


def check_names(path: Path, names: list[str], what: str = "channel") -> None:
    """Raise if a channel name appears twice."""
    seen = set()
    for name in names:
        if name in seen:
            raise RecordingError(f"{path}: {what} name {name!r} appears twice")
        seen.add(name)
