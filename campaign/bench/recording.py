"""A recording as read from its file, before any mapping to the model's signals.

:func:`read_recording` chooses the reader by the format (from the plan or the file's
extension) and returns a :class:`RawRecording`: one time base, the file's channels by their
names and the units the file declares. The readers share :mod:`~campaign.bench.base` (the
recording, the checks every format shares, the text decoding), whose names are importable
from here too; each reader raises :class:`~campaign.errors.RecordingError` with one line
naming the file.
"""

from __future__ import annotations

from collections.abc import Collection
from pathlib import Path

from ..errors import RecordingError
from .base import (
    GAP_FACTOR,
    TEXT_ENCODINGS,
    Decoded,
    RawRecording,
    bom_encoding,
    check_file,
    check_time,
    codec_name,
    decode_text,
    describe_content,
    duplicated,
)
from .comtrade import read_comtrade
from .csv import read_csv
from .mat import read_mat

__all__ = [
    "EXTENSIONS",
    "FORMATS",
    "GAP_FACTOR",
    "TEXT_ENCODINGS",
    "Decoded",
    "RawRecording",
    "bom_encoding",
    "check_file",
    "check_time",
    "codec_name",
    "decode_text",
    "describe_content",
    "duplicated",
    "format_of",
    "read_recording",
]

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


def read_recording(
    path,
    format: str | None = None,
    time_channel: str | None = None,
    channels: Collection[str] | None = None,
    encoding: str | None = None,
) -> RawRecording:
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
        row of a matrix); found by its name (``time``, ``time_s``, ``t``...) if absent, or,
        in a MAT-file without such a name, taken from the only increasing vector that fits
        ``channels``. COMTRADE has its own time (sample rates or timestamps) and ignores it.
    channels : collection of str, optional
        The names of the channels the plan maps. They tell the text encoding of a COMTRADE
        ``.cfg`` or a CSV header (the one under which they are found), and which time axis
        of a MAT-file fits; a bad or ambiguous channel among them is an error, the same
        problem in another channel a note (that channel is left out).
    encoding : str, optional
        The text encoding of the ``.cfg`` or the CSV (a Python codec name: ``utf-8``,
        ``cp1251``, ``gbk``...); detected if absent (see :func:`~campaign.bench.base.decode_text`).

    Raises
    ------
    RecordingError
        One line naming the file and the problem: missing or empty file, a file that is not
        what its format says, a corrupt header, a time base that goes back, repeats or has
        gaps, a missing or ambiguous time channel, a bad or ambiguous mapped channel.
    """
    path = Path(path)
    if not path.exists():
        raise RecordingError(f"{path}: recording file not found")
    fmt = format_of(path, format)
    wanted = None if channels is None else list(dict.fromkeys(channels))
    if fmt == "comtrade":
        raw = read_comtrade(path, wanted, encoding)
    else:
        check_file(path)
        if fmt == "csv":
            raw = read_csv(path, time_channel, wanted, encoding)
        else:
            raw = read_mat(path, time_channel, wanted)
    return raw
