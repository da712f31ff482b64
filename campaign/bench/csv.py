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
"""

from __future__ import annotations

import csv as _csv
import re
from pathlib import Path

import numpy as np

from ..errors import RecordingError
from .recording import RawRecording, check_names, check_time, describe_content

DELIMITERS = ("\t", ";", "|", ",")
_COMMENT = ("#", "%", "//")
_MAX_UNIT_ROWS = 3
_TIME_NAMES = re.compile(
    r"^(t|time|temps|zeit|tiempo|tempo)(?:[\s_]*(?:\[\s*(\w+)\s*\]|\(\s*(\w+)\s*\)|_(s|ms|us)))?$",
    re.IGNORECASE,
)
_BRACKET_UNIT = re.compile(r"^.*?\S\s*[\[(]\s*([^\])]+?)\s*[\])]\s*$")
_TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "min": 60.0}
_DELIMITER_NAMES = {"\t": "tab", ";": "';'", "|": "'|'", ",": "','", None: "whitespace"}


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _decode(path: Path, data: bytes) -> str:
    kind = describe_content(data[:4096])
    if kind != "text":
        raise RecordingError(f"{path}: not a text (CSV) file: it looks like {kind}")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        return data.decode("latin-1")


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


def read_csv(path: Path, time_channel: str | None = None) -> RawRecording:
    """Read a CSV/TSV recording (see the module's description)."""
    text = _decode(path, path.read_bytes())
    numbered = [
        (i + 1, line)
        for i, line in enumerate(text.splitlines())
        if line.strip() and not line.lstrip().startswith(_COMMENT)
    ]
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
    check_names(path, header, "column")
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
    channels = {name: values[:, j].copy() for j, name in enumerate(header) if j != tcol}
    units.pop(tname, None)
    notes = [
        f"CSV: {_DELIMITER_NAMES[delim]} delimiter, decimal "
        f"{'comma' if decimal_comma else 'point'}, {len(unit_rows)} unit row(s), "
        f"time column {tname!r}"
    ]
    return RawRecording(
        path=path, format="csv", time_s=time_s, channels=channels, units=units,
        trigger_time_s=None, notes=notes,
    )
