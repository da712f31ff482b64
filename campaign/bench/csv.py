"""CSV and TSV recordings: any delimiter, decimal commas, a header, optional unit rows.

The layout read::

    # optional comment lines (#, % or //)
    time_s;freq;P;gate          <- one header row of channel names
    s;Hz;MW;mm                  <- optional unit row(s): non-numeric rows after the header
    0,000;0,0;75,1;372,4        <- data, one row per sample
    0,010;0,0;75,1;372,4

The delimiter is sniffed (tab, ``;``, ``|``, ``,``, else whitespace); when it is not a comma,
a comma inside a number is a decimal comma (``0,005``, as the methodology writes). A unit in
brackets at the end of a name (``P [MW]``, ``gate (mm)``) counts as a declared unit when there
is no unit row; the name stays whole.

The text is UTF-8 (with or without a byte order mark), UTF-16 with one (a spreadsheet's
"Unicode text"), the recording's ``encoding``, or the code page under which the plan's
channel names are found in the header (:func:`~campaign.bench.base.decode_text`). The
time column is the recording's ``time_channel`` or the one column named like a time
(``time``, ``t``, ``time_s``, ``Zeit [ms]``...); several such columns are ambiguous. A column
name that appears twice is an error if the plan maps it, else left out with a note.
"""

from __future__ import annotations

import csv as _csv
import re
from collections.abc import Collection
from pathlib import Path

import numpy as np

from ..errors import RecordingError
from .base import (
    RawRecording,
    bom_encoding,
    check_time,
    decode_text,
    describe_content,
    duplicated,
)

DELIMITERS = ("\t", ";", "|", ",")
_COMMENT = ("#", "%", "//")
_MAX_UNIT_ROWS = 3
_TIME_NAMES = re.compile(
    r"^(t|time|temps|zeit|tiempo|tempo)(?:[\s_]*(?:\[\s*(\w+)\s*\]|\(\s*(\w+)\s*\)|_(s|ms|us)))?$",
    re.IGNORECASE,
)
_BRACKET_UNIT = re.compile(r"^.*?\S\s*[\[(]\s*([^\])]+?)\s*[\])]\s*$")
_TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "min": 60.0,
               "с": 1.0, "сек": 1.0, "мс": 1e-3, "秒": 1.0, "毫秒": 1e-3}
_DELIMITER_NAMES = {"\t": "tab", ";": "';'", "|": "'|'", ",": "','", None: "whitespace"}
_HEAD_BYTES = 1 << 16
"""The encoding is found on the lines within the first 64 kB (the header is there)."""


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _content_lines(text: str) -> list[tuple[int, str]]:
    """The lines that are neither blank nor comments, with their 1-based numbers."""
    return [
        (i + 1, line)
        for i, line in enumerate(text.splitlines())
        if line.strip() and not line.lstrip().startswith(_COMMENT)
    ]


def header_names(text: str) -> dict[str, str]:
    """How a CSV's text names its columns: name -> place and what is under it, in words.

    What :func:`~campaign.bench.base.decode_text` compares between encodings.
    """
    lines = [line for _, line in _content_lines(text)[: _MAX_UNIT_ROWS + 50]]
    if not lines:
        raise ValueError("no lines")
    rows = _split(lines[:2], sniff_delimiter(lines))
    under = rows[1] if len(rows) > 1 else []
    return {
        name: f"column {j + 1}" + (f" over {under[j]!r}" if j < len(under) else "")
        for j, name in enumerate(rows[0])
    }


def _decode(path: Path, data: bytes, wanted, encoding) -> tuple[str, str, str | None]:
    if bom_encoding(data) is None:  # UTF-16 holds NUL bytes: look at it only without a BOM
        kind = describe_content(data[:4096])
        if kind != "text":
            raise RecordingError(f"{path}: not a text (CSV) file: it looks like {kind}")
    decoded = decode_text(path, data, wanted, header_names, encoding, head=_HEAD_BYTES)
    text = decoded.text[1:] if decoded.text.startswith("\ufeff") else decoded.text
    return text, decoded.encoding, decoded.note


def sniff_delimiter(lines: list[str]) -> str | None:
    """The delimiter that splits the header and the data lines alike (None: whitespace)."""
    header, body = lines[0], lines[1:] or lines[:1]
    for delim in DELIMITERS:
        n = header.count(delim)
        if n == 0:
            continue
        same = sum(line.count(delim) in (n, n + 1) for line in body)
        if same >= 0.9 * len(body):
            return delim
    if len(header.split()) > 1:
        return None
    raise ValueError("a single column")


def _split(lines: list[str], delim: str | None) -> list[list[str]]:
    if delim is None:
        return [line.split() for line in lines]
    return [[cell.strip() for cell in row] for row in _csv.reader(lines, delimiter=delim)]


def read_csv(
    path: Path,
    time_channel: str | None = None,
    wanted: Collection[str] | None = None,
    encoding: str | None = None,
) -> RawRecording:
    """Read a CSV/TSV recording (see the module's description).

    Parameters
    ----------
    path : Path
    time_channel : str, optional
        The time column; the one named like a time if absent.
    wanted : collection of str, optional
        The columns the plan maps: they choose the text encoding, and a duplicated one is an
        error.
    encoding : str, optional
        The file's text encoding; detected if absent.
    """
    text, text_encoding, encoding_note = _decode(path, path.read_bytes(), wanted, encoding)
    numbered = _content_lines(text)
    if not numbered:
        raise RecordingError(f"{path}: the file has no data (only blank or comment lines)")
    lines = [line for _, line in numbered]
    try:
        delim = sniff_delimiter(lines[: _MAX_UNIT_ROWS + 50])
    except ValueError:
        raise RecordingError(
            f"{path}: cannot find the delimiter: the header {lines[0][:60]!r} is a single column "
            f"(expected a time column and channels separated by tab, ';', '|', ',' or spaces)"
        ) from None
    rows = _split(lines, delim)
    header = rows[0]
    while header and header[-1] == "":
        header = header[:-1]
    ncol = len(header)
    if all(_is_number(c) for c in header):
        raise RecordingError(
            f"{path}: no header row of channel names (line {numbered[0][0]} holds numbers)"
        )
    if any(c == "" for c in header):
        raise RecordingError(
            f"{path}: the header (line {numbered[0][0]}) has an empty column name "
            f"(column {header.index('') + 1})"
        )
    wanted_set = set(wanted or ()) | ({time_channel} if time_channel else set())
    dups = duplicated(path, header, wanted_set, "column")
    # a comma that does not delimit can only be a decimal comma (0,005)
    decimal_comma = delim != "," and any("," in line for line in lines[1:])

    def numeric(cell: str) -> bool:
        if cell == "":
            return True
        return _is_number(cell.replace(",", ".") if decimal_comma else cell)

    # unit rows: the non-numeric rows right after the header
    first = 1
    unit_rows = []
    while first < len(rows) and len(unit_rows) < _MAX_UNIT_ROWS and not all(
        numeric(c) for c in rows[first]
    ):
        unit_rows.append(rows[first])
        first += 1
    data_rows = rows[first:]
    if not data_rows:
        raise RecordingError(f"{path}: the file has a header but no data rows")

    units: dict[str, str | None] = {}
    if unit_rows:
        for j, name in enumerate(header):
            cell = unit_rows[0][j].strip("[]() ") if j < len(unit_rows[0]) else ""
            units[name] = cell or None
    else:
        for name in header:
            m = _BRACKET_UNIT.match(name)
            units[name] = m.group(1) if m else None

    # the data as a matrix
    cells = []
    for k, row in enumerate(data_rows):
        if len(row) != ncol:
            extra = row[ncol:]
            if len(row) > ncol and all(c == "" for c in extra):
                row = row[:ncol]
            else:
                line_no = numbered[first + k][0]
                raise RecordingError(
                    f"{path}: line {line_no} has {len(row)} fields, the header has {ncol}"
                )
        cells.append(row)
    if decimal_comma:
        cells = [[c.replace(",", ".") or "nan" for c in row] for row in cells]
    else:
        cells = [[c or "nan" for c in row] for row in cells]
    try:
        values = np.array(cells, dtype=float)
    except ValueError:
        for k, row in enumerate(cells):
            for j, cell in enumerate(row):
                if not _is_number(cell):
                    raise RecordingError(
                        f"{path}: non-numeric value {data_rows[k][j]!r} at line "
                        f"{numbered[first + k][0]}, column {header[j]!r}"
                    ) from None
        raise
    values = values.reshape(len(cells), ncol)

    # the time column
    if time_channel is not None:
        if time_channel not in header:
            raise RecordingError(
                f"{path}: time column {time_channel!r} not found; columns: {', '.join(header)}"
            )
        tcol = header.index(time_channel)
    else:
        matches = [j for j, name in enumerate(header) if _TIME_NAMES.match(name.strip())]
        if not matches:
            raise RecordingError(
                f"{path}: no time column (none named time, time_s, t...); give the "
                f"recording's time_channel; columns: {', '.join(header)}"
            )
        if len(matches) > 1:
            raise RecordingError(
                f"{path}: several columns are named like a time "
                f"({', '.join(repr(header[j]) for j in matches)}): give the recording's "
                f"time_channel"
            )
        tcol = matches[0]
    tname = header[tcol]
    m = _TIME_NAMES.match(tname.strip())
    tunit = units.get(tname) or (m and next((g for g in m.groups()[1:] if g), None)) or "s"
    if tunit not in _TIME_UNITS:
        raise RecordingError(
            f"{path}: time column {tname!r} has the unit {tunit!r}; expected one of "
            f"{', '.join(_TIME_UNITS)}"
        )
    time_s = values[:, tcol] * _TIME_UNITS[tunit]
    check_time(path, time_s, f"time column {tname!r}")
    channels = {name: values[:, j].copy() for j, name in enumerate(header)
                if j != tcol and name not in dups}
    units = {name: u for name, u in units.items() if name in channels}
    notes = [
        f"CSV: {_DELIMITER_NAMES[delim]} delimiter, decimal "
        f"{'comma' if decimal_comma else 'point'}, {len(unit_rows)} unit row(s), "
        f"time column {tname!r}"
    ]
    if encoding_note:
        notes.append(encoding_note)
    if dups:
        notes.append("left out, not mapped: " + "; ".join(
            f"{name!r} (columns {', '.join(map(str, ks))}: one name)" for name, ks in dups.items()))
    return RawRecording(
        path=path, format="csv", time_s=time_s, channels=channels, units=units,
        trigger_time_s=None, notes=notes, encoding=text_encoding,
    )
