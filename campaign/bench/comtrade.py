"""COMTRADE recordings (IEEE C37.111-1991/1999/2013): a ``.cfg``/``.dat`` pair or a ``.cff``.

The data are read by the `comtrade <https://pypi.org/project/comtrade/>`_ package, after a
check of the ``.cfg``'s structure here (the package's own errors on a corrupt header are
``int()`` failures without a line number, and it reads a short ``.dat`` silently as zeros).

What the package does, and what this module adds:

* analog values: the package applies ``a*x + b`` (``.analog``), in double precision when asked;
  it keeps but does not apply the ``primary``, ``secondary`` and ``P``/``S`` fields. A channel
  flagged ``S`` holds secondary values: this module multiplies them by
  ``primary / secondary`` to give primary values.
* time: the package computes it from the sample rates, or from the timestamps times
  ``timemult`` when ``nrates`` is 0; it ignores the channel skew in ``.time``: this module
  interpolates a skewed channel back onto ``.time``. With several sample rates the record
  is interpolated (linearly) onto the fastest rate's uniform times.
* trigger: the difference of the cfg's trigger and start timestamps (``trigger_time``),
  placed on the file's time base.
* ASCII, BINARY, BINARY32 and FLOAT32 data files; status (digital) channels are not read.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import RecordingError
from .recording import RawRecording, check_file, check_names, check_time, describe_content

REVISIONS = ("1991", "1999", "2001", "2013")
DATA_FORMATS = {"ASCII": 0, "BINARY": 2, "BINARY32": 4, "FLOAT32": 4}
"""Data file formats and the bytes of one analog value (0: text)."""

_COUNTS = re.compile(r"^\s*(\d+)\s*,\s*(\d+)\s*A\s*,\s*(\d+)\s*D\s*$", re.IGNORECASE)
_TIMESTAMP = re.compile(
    r"^\s*\d{1,2}/\d{1,2}/\d{2,4}\s*,\s*\d{1,2}:\d{2}:\d{1,2}(?:\.\d{1,12})?\s*$"
)
_CFF_SECTION = re.compile(rb"(?im)^---\s*file type:\s*([a-z]+)[^\n]*---\s*$")


@dataclass(frozen=True)
class CfgLayout:
    """The structure of a ``.cfg``, as checked by :func:`check_cfg`."""

    rev_year: str
    analog_count: int
    status_count: int
    sample_rates: list[tuple[float, int]]
    total_samples: int
    data_format: str
    has_timestamps: bool


def comtrade_files(path: Path) -> tuple[Path, Path | None]:
    """The ``.cfg`` and ``.dat`` of a recording given by either (``.cff``: itself, None)."""
    ext = path.suffix.lower()
    if ext == ".cff":
        return path, None

    def beside(want: str) -> Path:
        for candidate in (path.with_suffix(want), path.with_suffix(want.upper())):
            if candidate.exists():
                return candidate
        return path.with_suffix(want if path.suffix.islower() else want.upper())

    if ext == ".dat":
        return beside(".cfg"), path
    return path, beside(".dat")


def _fail(path: Path, line_no: int, text: str) -> RecordingError:
    return RecordingError(f"{path}: corrupt COMTRADE header: line {line_no}: {text}")


def check_cfg(path: Path, text: str) -> CfgLayout:
    """Check the structure of a ``.cfg`` (line by line) and return its layout.

    Raises
    ------
    RecordingError
        "corrupt COMTRADE header" with the line and what was expected there.
    """
    lines = text.replace("\x1a", "").splitlines()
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
    if rev not in REVISIONS:
        raise _fail(path, 1, f"unknown revision year {rev!r} (expected {', '.join(REVISIONS)})")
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
            float(fields[5])
            float(fields[6] or 0)
            float(fields[8])
            float(fields[9])
            if rev != "1991" and len(fields) >= 13:
                float(fields[10])
                float(fields[11])
        except ValueError:
            raise _fail(
                path, pos, f"analog channel {k + 1}: a number field (n, a, b, min, max, primary, "
                f"secondary) is not a number in {line[:80]!r}"
            ) from None
        if float(fields[5]) == 0:
            raise _fail(path, pos, f"analog channel {fields[1]!r} has the multiplier a = 0")
    for k in range(n_d):
        line = take(f"status channel {k + 1} of {n_d}")
        fields = line.split(",")
        if len(fields) < 3 or not fields[0].strip().isdigit() or len(fields) > 6:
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
    for k in range(max(nrates, 1)):
        line = take(f"sample rate {k + 1}")
        fields = [f.strip() for f in line.split(",")]
        try:
            samp, endsamp = float(fields[0]), int(fields[1])
            if len(fields) != 2:
                raise ValueError
        except (ValueError, IndexError):
            raise _fail(path, pos, f"expected 'samp,endsamp', got {line[:60]!r}") from None
        if nrates > 0 and not (samp > 0 and math.isfinite(samp)):
            raise _fail(path, pos, f"sample rate {samp:g} Hz must be positive")
        if endsamp < 1 or (rates and endsamp <= rates[-1][1]):
            raise _fail(path, pos, f"last sample number {endsamp} does not follow the previous")
        rates.append((samp, endsamp))
    stamps = []
    for what in ("the start timestamp", "the trigger timestamp"):
        line = take(what)
        if line.strip() and not _TIMESTAMP.match(line):
            raise _fail(path, pos, f"expected {what} 'dd/mm/yyyy,hh:mm:ss.ssssss', got {line[:60]!r}")
        stamps.append(bool(line.strip()))
    ft = take("the data file type").strip().upper()
    if ft not in DATA_FORMATS:
        raise _fail(path, pos, f"unknown data file type {ft[:20]!r} (expected {', '.join(DATA_FORMATS)})")
    if rev != "1991" and pos < len(lines):
        mult = take("the time multiplier").strip()
        if mult and not (_is_float(mult) and float(mult) > 0):
            raise _fail(path, pos, f"expected the time multiplier, got {mult[:60]!r}")
    return CfgLayout(
        rev_year=rev,
        analog_count=n_a,
        status_count=n_d,
        sample_rates=rates,
        total_samples=rates[-1][1],
        data_format=ft,
        has_timestamps=all(stamps),
    )


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _check_dat(cfg_path: Path, dat_path: Path, layout: CfgLayout) -> None:
    if not dat_path.exists():
        raise RecordingError(f"{cfg_path}: the COMTRADE data file {dat_path.name} is not beside it")
    check_file(dat_path, "COMTRADE data")
    data = dat_path.read_bytes()
    n, n_a, n_d = layout.total_samples, layout.analog_count, layout.status_count
    width = DATA_FORMATS[layout.data_format]
    if width == 0:
        kind = describe_content(data[:4096])
        if kind != "text":
            raise RecordingError(
                f"{dat_path}: the cfg says ASCII data but the data file is {kind}"
            )
        rows = [r for r in data.decode("latin-1").replace("\x1a", "").splitlines() if r.strip()]
        fields = len(rows[0].split(",")) if rows else 0
        if rows and fields != 2 + n_a + n_d:
            raise RecordingError(
                f"{dat_path}: data line 1 has {fields} fields; the cfg's {n_a} analog and {n_d} "
                f"status channels need {2 + n_a + n_d}"
            )
        found = len(rows)
    else:
        row = 8 + width * n_a + 2 * math.ceil(n_d / 16)
        if len(data) % row:
            raise RecordingError(
                f"{dat_path}: {len(data)} bytes are not a whole number of {row}-byte "
                f"{layout.data_format} samples for {n_a} analog and {n_d} status channels"
            )
        found = len(data) // row
    if found < n:
        raise RecordingError(
            f"{dat_path}: the data file has {found} samples, the cfg says {n} (truncated?)"
        )


def _decode_text(path: Path, data: bytes) -> tuple[str, str]:
    kind = describe_content(data[:4096])
    if kind != "text":
        raise RecordingError(f"{path}: not a COMTRADE configuration (text) file: it looks like {kind}")
    try:
        return data.decode("utf-8"), "utf-8"
    except UnicodeDecodeError:
        return data.decode("latin-1"), "latin-1"


def read_comtrade(path: Path) -> RawRecording:
    """Read a COMTRADE recording (see the module's description).

    Parameters
    ----------
    path : Path
        The ``.cfg``, the ``.dat`` (the ``.cfg`` beside it is read) or a ``.cff``.
    """
    import comtrade  # the PyPI package, not this module

    cfg_path, dat_path = comtrade_files(path)
    check_file(cfg_path, "COMTRADE configuration")
    data = cfg_path.read_bytes()
    if dat_path is None:  # .cff: check its CFG section
        sections = list(_CFF_SECTION.finditer(data))
        cfg_parts = [
            (s, sections[i + 1].start() if i + 1 < len(sections) else len(data))
            for i, s in enumerate(sections)
            if s.group(1).upper() == b"CFG"
        ]
        if not cfg_parts:
            raise RecordingError(f"{cfg_path}: not a COMTRADE .cff file: no '--- file type: CFG ---'")
        s, end = cfg_parts[0]
        text, encoding = _decode_text(cfg_path, data[s.end() : end].lstrip(b"\r\n"))
    else:
        text, encoding = _decode_text(cfg_path, data)
    layout = check_cfg(cfg_path, text)
    if dat_path is not None:
        _check_dat(cfg_path, dat_path, layout)

    rec = comtrade.Comtrade(ignore_warnings=True, use_numpy_arrays=True, use_double_precision=True)
    try:
        rec.load(str(cfg_path), None if dat_path is None else str(dat_path), encoding=encoding)
    except Exception as err:  # the package raises bare ValueError, IndexError, struct errors
        raise RecordingError(
            f"{cfg_path}: cannot read the COMTRADE record: {type(err).__name__}: {err}"
        ) from None

    time_s = np.asarray(rec.time, dtype=float)[: layout.total_samples].copy()
    names = [ch.name for ch in rec.cfg.analog_channels]
    check_names(cfg_path, names, "analog channel")
    channels: dict[str, np.ndarray] = {}
    units: dict[str, str | None] = {}
    notes: list[str] = [
        f"COMTRADE {layout.rev_year} {layout.data_format}, {layout.analog_count} analog channels"
    ]
    secondary = []
    for ch, values in zip(rec.cfg.analog_channels, rec.analog, strict=True):
        v = np.asarray(values, dtype=float)[: time_s.size].copy()
        if ch.pors.strip().upper() == "S":
            if ch.secondary == 0 or ch.primary == 0:
                raise RecordingError(
                    f"{cfg_path}: analog channel {ch.name!r} holds secondary values (S) but its "
                    f"ratio is {ch.primary:g}/{ch.secondary:g}"
                )
            v *= ch.primary / ch.secondary
            secondary.append(f"{ch.name} x {ch.primary:g}/{ch.secondary:g}")
        if ch.skew:
            v = np.interp(time_s, time_s + ch.skew * 1e-6, v)
        channels[ch.name] = v
        units[ch.name] = ch.uu.strip() or None
    if secondary:
        notes.append("secondary values converted to primary: " + ", ".join(secondary))

    trigger = None
    if layout.has_timestamps:
        trigger = float(time_s[0] + rec.trigger_time)
    if len({r for r, _ in layout.sample_rates}) > 1 and layout.sample_rates[0][0] > 0:
        _check_monotonic(cfg_path, time_s)
        fastest = max(r for r, _ in layout.sample_rates)
        n = int(math.floor((time_s[-1] - time_s[0]) * fastest + 1e-9)) + 1
        grid = time_s[0] + np.arange(n) / fastest
        channels = {k: np.interp(grid, time_s, v) for k, v in channels.items()}
        notes.append(
            f"{len(layout.sample_rates)} sample rates ("
            + ", ".join(f"{r:g} Hz" for r, _ in layout.sample_rates)
            + f") interpolated onto {fastest:g} Hz"
        )
        time_s = grid
    else:
        check_time(cfg_path, time_s)
    return RawRecording(
        path=cfg_path, format="comtrade", time_s=time_s, channels=channels, units=units,
        trigger_time_s=trigger, notes=notes,
    )


def _check_monotonic(path: Path, time_s: np.ndarray) -> None:
    """Check a multi-rate time base: increasing, no repeats (its steps differ by design)."""
    dt = np.diff(time_s)
    bad = np.flatnonzero(dt <= 0)
    if bad.size:
        i = bad[0] + 1
        raise RecordingError(
            f"{path}: time is not increasing at sample {i + 1} (t = {time_s[i]:.6g} s after "
            f"{time_s[i - 1]:.6g} s)"
        )
