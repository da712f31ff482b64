"""The configuration (``.cfg``) of a COMTRADE recording, checked line by line.

:func:`check_cfg` reads the structure of a ``.cfg`` (IEEE C37.111-1991/1999/2013) before the
`comtrade <https://pypi.org/project/comtrade/>`_ package is given it: the package's own errors
on a corrupt header are ``int()`` failures without a line number. It returns the layout the
data file is then checked against (:class:`CfgLayout`) and the text as the package can read
it, with a note for each thing read other than the standard says (a revision year no
standard has, a padded sample-rate list, a malformed time stamp or time multiplier).
:func:`analog_names` is how the channel names of a cfg are compared between text encodings.
The data file and the record are read in :mod:`~campaign.bench.comtrade`.
"""

from __future__ import annotations

import datetime as _dt
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import RecordingError

REVISIONS = ("1991", "1999", "2001", "2013")
DATA_FORMATS = {"ASCII": 0, "BINARY": 2, "BINARY32": 4, "FLOAT32": 4}
"""Data file formats and the bytes of one analog value (0: text)."""

_COUNTS = re.compile(r"^\s*(\d+)\s*,\s*(\d+)\s*A\s*,\s*(\d+)\s*D\s*$", re.IGNORECASE)
_TIMESTAMP = re.compile(
    r"^\s*(\d{1,2})/(\d{1,2})/(\d{1,4})\s*,\s*(\d{1,2}):(\d{1,2}):(\d{1,2})(\.\d{0,12})?\s*$"
)


@dataclass(frozen=True)
class CfgLayout:
    """The structure of a ``.cfg``, as checked by :func:`check_cfg`.

    Attributes
    ----------
    rev_year : str
        The revision year as the file says it.
    layout : str
        The revision whose layout is read (``'1999'`` for a year no standard has).
    sample_rates : list of (float, int)
        ``(rate_hz, last sample number)`` of each non-empty segment.
    has_timestamps : bool
        Both time stamps are there and valid: the trigger can be taken from them.
    package_text : str
        The cfg as given to the ``comtrade`` package (revision year, time stamps and
        trailing lines made readable for it).
    notes : list of str
        What was read other than the standard says.
    """

    rev_year: str
    layout: str
    analog_count: int
    status_count: int
    sample_rates: list[tuple[float, int]]
    total_samples: int
    data_format: str
    has_timestamps: bool
    package_text: str = ""
    notes: list[str] = field(default_factory=list)



def _fail(path: Path, line_no: int, text: str) -> RecordingError:
    return RecordingError(f"{path}: corrupt COMTRADE header: line {line_no}: {text}")


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def analog_names(text: str) -> dict[str, str]:
    """How a cfg's text names its analog channels: name -> place and unit, in words.

    What :func:`~campaign.bench.base.decode_text` compares between encodings.

    Raises
    ------
    ValueError
        If the text does not have the channel counts on line 2 and as many channel lines.
    """
    lines = text.replace("\x1a", "").splitlines()
    m = _COUNTS.match(lines[1]) if len(lines) > 1 else None
    if not m or len(lines) < 2 + int(m.group(2)):
        raise ValueError("not a cfg")
    out: dict[str, str] = {}
    for k, line in enumerate(lines[2 : 2 + int(m.group(2))], start=1):
        fields = [f.strip() for f in line.split(",")]
        if len(fields) < 5:
            raise ValueError("not a cfg")
        where = f"analog channel {k} in {fields[4]!r}"
        out[fields[1]] = f"{out[fields[1]]} and {where}" if fields[1] in out else where
    return out


def _stamp_problem(groups: tuple, layout: str) -> str | None:
    """Why a time stamp's fields are no date and time (as the package reads them), or None."""
    a, b, year, hh, mm, ss = (int(g) for g in groups[:6])
    month, day = (a, b) if layout == "1991" else (b, a)
    try:
        _dt.datetime(max(year, 1), max(month, 1), max(day, 1), hh, mm, ss)
    except ValueError as err:
        order = "mm/dd/yyyy" if layout == "1991" else "dd/mm/yyyy"
        return f"not a date and time as {order} ({err})"
    return None


def check_cfg(path: Path, text: str) -> CfgLayout:
    """Check the structure of a ``.cfg`` (line by line) and return its layout.

    Raises
    ------
    RecordingError
        "corrupt COMTRADE header" with the line and what was expected there.
    """
    lines = text.replace("\x1a", "").splitlines()
    out = list(lines)  # the text given to the package
    notes: list[str] = []
    pos = 0

    def take(what: str) -> str:
        nonlocal pos
        if pos >= len(lines):
            raise RecordingError(
                f"{path}: corrupt COMTRADE header: the file ends at line {len(lines)}, "
                f"before {what} (truncated cfg, or wrong channel counts on line 2?)"
            )
        pos += 1
        return lines[pos - 1]

    first = [f.strip() for f in take("the station line").split(",")]
    if len(first) < 2 or len(first) > 3:
        raise _fail(path, 1, f"expected 'station_name,rec_dev_id,rev_year', got {lines[0][:60]!r}")
    rev = first[2] if len(first) == 3 else "1991"
    layout = rev
    if rev not in REVISIONS:
        if rev and not re.fullmatch(r"\d{1,4}", rev):
            raise _fail(
                path, 1, f"the revision year {rev!r} is not a year (expected "
                f"'station_name,rec_dev_id,rev_year' with 1991, 1999, 2001 or 2013)"
            )
        layout = "1999"
        out[0] = ",".join([*lines[0].split(",")[:2], layout])
        notes.append(
            f"revision year {rev or '(empty)'!r} is none of {', '.join(REVISIONS)}: read with "
            f"the 1999 layout (dd/mm/yyyy time stamps, a time multiplier, 99999 for missing "
            f"values)"
        )
    counts = take("the channel counts")
    m = _COUNTS.match(counts)
    if not m:
        raise _fail(path, 2, f"expected the channel counts 'TT,##A,##D', got {counts[:60]!r}")
    total, n_a, n_d = (int(g) for g in m.groups())
    if total != n_a + n_d:
        raise _fail(
            path, 2, f"{total} channels in all but {n_a} analog + {n_d} status = {n_a + n_d}"
        )
    min_fields = 10
    for k in range(n_a):
        line = take(f"analog channel {k + 1} of {n_a}")
        fields = [f.strip() for f in line.split(",")]
        if len(fields) < min_fields:
            raise _fail(
                path, pos, f"analog channel {k + 1} of {n_a} has {len(fields)} fields, expected "
                f"13 ({min_fields} in 1991): is the analog count on line 2 right?"
            )
        try:
            int(fields[0])
            for i in (5, 8, 9, *(i for i in (10, 11) if i < len(fields))):
                float(fields[i])
            float(fields[6] or 0)
            float(fields[7] or 0)
        except ValueError:
            raise _fail(
                path, pos, f"analog channel {k + 1}: a number field (n, a, b, skew, min, max, "
                f"primary, secondary) is not a number in {line[:80]!r}"
            ) from None
    for k in range(n_d):
        line = take(f"status channel {k + 1} of {n_d}")
        fields = [f.strip() for f in line.split(",")]
        y = fields[4] if len(fields) > 4 else ""
        if (len(fields) < 3 or not fields[0].isdigit() or len(fields) > 6
                or (y and not y.lstrip("+-").isdigit())):
            raise _fail(
                path, pos, f"status channel {k + 1} of {n_d}: expected 'Dn,ch_id,ph,ccbm,y', got "
                f"{line[:60]!r}: is the status count on line 2 right?"
            )
    freq = take("the line frequency").strip()
    if freq and not _is_float(freq):
        raise _fail(
            path, pos, f"expected the line frequency, got {freq[:60]!r}: are the channel counts "
            f"on line 2 right?"
        )
    nrates_text = take("the number of sample rates").strip()
    if not nrates_text.isdigit():
        raise _fail(path, pos, f"expected the number of sample rates, got {nrates_text[:60]!r}")
    nrates = int(nrates_text)
    rates: list[tuple[float, int]] = []
    padding = []
    for k in range(max(nrates, 1)):
        line = take(f"sample rate {k + 1}")
        fields = [f.strip() for f in line.split(",")]
        try:
            samp, endsamp = float(fields[0]), int(fields[1])
            if len(fields) != 2:
                raise ValueError
        except (ValueError, IndexError):
            raise _fail(path, pos, f"expected 'samp,endsamp', got {line[:60]!r}") from None
        if rates and endsamp == rates[-1][1]:
            padding.append(k + 1)  # an empty segment: the package skips it too
            continue
        if nrates > 0 and not (samp > 0 and math.isfinite(samp)):
            raise _fail(path, pos, f"sample rate {samp:g} Hz must be positive")
        if endsamp < 1 or (rates and endsamp < rates[-1][1]):
            raise _fail(path, pos, f"last sample number {endsamp} does not follow the previous")
        rates.append((samp, endsamp))
    if padding:
        notes.append(
            f"sample rate{'s' if len(padding) > 1 else ''} {', '.join(map(str, padding))} of "
            f"{nrates} repeat the last sample number {rates[-1][1]} (an empty segment, ignored)"
        )
    stamps = []
    for what in ("start", "trigger"):
        line = take(f"the {what} time stamp")
        m = _TIMESTAMP.match(line)
        problem = None
        if not line.strip():
            problem = "empty"
        elif not m:
            problem = f"{line.strip()[:40]!r} is not 'dd/mm/yyyy,hh:mm:ss.ssssss'"
        else:
            problem = _stamp_problem(m.groups(), layout)
            if problem:
                problem = f"{line.strip()!r} is {problem}"
            else:  # as the package's pattern wants it: 2-digit minutes, a fraction of a second
                a, b, year, hh, mm, ss = m.groups()[:6]
                out[pos - 1] = (f"{int(a):02d}/{int(b):02d}/{year},{int(hh):02d}:{int(mm):02d}:"
                                f"{int(ss):02d}.{(m.group(7) or '.')[1:] or '0'}")
        if problem:
            out[pos - 1] = ""
            notes.append(f"line {pos}: the {what} time stamp {problem}: no trigger from the cfg")
        stamps.append(problem is None)
    ft = take("the data file type").strip().upper()
    if ft not in DATA_FORMATS:
        raise _fail(path, pos, f"unknown data file type {ft[:20]!r} (expected {', '.join(DATA_FORMATS)})")
    if layout != "1991" and pos < len(lines):
        mult = take("the time multiplier").strip()
        if mult and not (_is_float(mult) and float(mult) > 0 and math.isfinite(float(mult))):
            if nrates == 0:
                raise _fail(path, pos, f"expected the time multiplier (> 0) of the time stamps, "
                            f"got {mult[:60]!r}")
            out[pos - 1] = "1"
            notes.append(f"line {pos}: time multiplier {mult[:20]!r} ignored (the sample rates "
                         f"give the time)")
    if layout == "2013" and pos < len(lines):
        # time_code,local_code and tmq_code,leapsec: not used; the package needs two fields
        for k in range(pos, min(pos + 2, len(lines))):
            if lines[k].strip() and len(lines[k].split(",")) != 2:
                notes.append(f"line {k + 1}: {lines[k][:40]!r} is not 'time_code,local_code' or "
                             f"'tmq_code,leapsec': ignored")
                del out[k:]
                break
    return CfgLayout(
        rev_year=rev,
        layout=layout,
        analog_count=n_a,
        status_count=n_d,
        sample_rates=rates,
        total_samples=rates[-1][1],
        data_format=ft,
        has_timestamps=all(stamps),
        package_text="\n".join(out) + "\n",
        notes=notes,
    )
