"""COMTRADE recordings (IEEE C37.111-1991/1999/2013): a ``.cfg``/``.dat`` pair or a ``.cff``.

The data are read by the `comtrade <https://pypi.org/project/comtrade/>`_ package
(``Comtrade.read`` on the decoded ``.cfg`` text and the ``.dat`` content), after a check of
the ``.cfg``'s structure (:mod:`~campaign.bench.comtrade_cfg`) and of the data file's size
here: the package's own errors on a corrupt header are ``int()`` failures without a line
number, it reads a short ``.dat`` silently as zeros, and it allocates the declared sample
count before reading.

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

What real recorders write and this module reads, with a note in the recording's ``notes``:

* a revision year that is none of 1991, 1999, 2001, 2013 (``1997``, ``2000``, ``0``...):
  the 1999 layout (the year field only exists since 1999), as the package reads it too,
  the time multiplier included;
* text that is not UTF-8 (a cp1251 or GBK ``.cfg``): decoded in the encoding under which the
  plan's channel names are found, or the recording's ``encoding``
  (:func:`~campaign.bench.base.decode_text`);
* one odd channel among many (multiplier ``a = 0``, two channels of one name, secondary
  values without a ratio): left out when the plan does not map it, an error when it does;
* a sample-rate list padded with empty segments (the last sample number repeated), blank
  lines or a trailing comma in an ASCII ``.dat``, time stamps without a fraction of a
  second, a malformed or impossible time stamp (no trigger then), a data file longer than
  the cfg declares.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Collection
from pathlib import Path

import numpy as np

from ..errors import RecordingError
from .base import (
    RawRecording,
    check_file,
    check_time,
    decode_text,
    describe_content,
    duplicated,
)
from .comtrade_cfg import DATA_FORMATS, REVISIONS, CfgLayout, analog_names, check_cfg

__all__ = [
    "DATA_FORMATS",
    "MAX_CFG_BYTES",
    "REVISIONS",
    "CfgLayout",
    "analog_names",
    "check_cfg",
    "comtrade_files",
    "read_comtrade",
]

MAX_CFG_BYTES = 64 * 2**20
"""A ``.cfg`` larger than this is not one (a cfg of 10 000 channels is about 1 MB)."""

_CFF_HEADER = re.compile(
    rb"(?im)^[ \t]*---[ \t]*file type:[ \t]*([a-z]+)(?:[ \t]+([a-z0-9]+)(?:[ \t]*:[ \t]*(\d+))?)?"
    rb"[ \t]*---[ \t]*\r?$"
)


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


# ----------------------------------------------------------------- the data


def _dat_content(where: Path, data: bytes, layout: CfgLayout) -> tuple[str | bytes, list[str]]:
    """The data as the package reads them, after checking their size against the cfg's.

    ASCII: the text without blank lines (and a trailing comma), every line with the cfg's
    field count; binary: the bytes. Nothing is allocated from the declared sample count.
    """
    n, n_a, n_d = layout.total_samples, layout.analog_count, layout.status_count
    width = DATA_FORMATS[layout.data_format]
    notes: list[str] = []
    kind = describe_content(data[:4096])
    if width == 0:
        if kind != "text":
            raise RecordingError(f"{where}: the cfg says ASCII data but the data file is {kind}")
        lines = data.decode("latin-1").replace("\x1a", "").splitlines()
        need = 2 + n_a + n_d
        rows: list[str] = []
        blank = pending = trailing_comma = extra = 0
        for i, line in enumerate(lines, start=1):
            if not line.strip():
                pending += 1  # counted once a data line follows
                continue
            if len(rows) == n:
                extra += 1
                continue
            blank, pending = blank + pending, 0
            count = line.count(",") + 1
            if count == need + 1 and line.rstrip().endswith(","):
                line = line.rstrip()[:-1]
                trailing_comma += 1
            elif count != need:
                raise RecordingError(
                    f"{where}: data line {i} has {count} fields; the cfg's {n_a} analog and "
                    f"{n_d} status channels need {need}"
                )
            rows.append(line)
        if blank:
            notes.append(f"{blank} blank line{'s' if blank > 1 else ''} between the data lines "
                         f"skipped")
        if trailing_comma:
            notes.append(f"a trailing comma on {trailing_comma} data line(s) ignored")
        found = len(rows)
        content: str | bytes = "\n".join(rows) + "\n"
    else:
        if kind == "text" and data[:1].isdigit():
            raise RecordingError(
                f"{where}: the cfg says {layout.data_format} data but the data file is text "
                f"(ASCII data? the cfg's data file type is then wrong)"
            )
        row = 8 + width * n_a + 2 * math.ceil(n_d / 16)
        found = len(data) // row
        if len(data) % row and found < n:
            raise RecordingError(
                f"{where}: {len(data)} bytes are not a whole number of {row}-byte "
                f"{layout.data_format} samples for {n_a} analog and {n_d} status channels"
            )
        extra = found - n
        content = data[: n * row]
    if found < n:
        raise RecordingError(
            f"{where}: the data file has {found} samples, the cfg says {n} (truncated?)"
        )
    if extra > 0:
        notes.append(f"the data file holds {extra} sample(s) more than the cfg's {n}: not read")
    return content, notes


def _ascii_problem(where: Path, rows: list[str], layout: CfgLayout, names: list[str]) -> str | None:
    """Where an ASCII data file holds what the package cannot read: line, field, value."""
    missing = "" if layout.layout == "1991" else "99999"
    n_a = layout.analog_count
    for i, line in enumerate(rows, start=1):
        cells = [c.strip() for c in line.split(",")]
        checks = [(0, int, "the sample number"), (1, float, "the time stamp")]
        checks += [(2 + k, float, f"channel {names[k]!r}") for k in range(n_a)]
        checks += [(2 + n_a + k, int, f"status channel {k + 1}") for k in range(layout.status_count)]
        for j, kind, what in checks:
            cell = cells[j]
            if (j == 1 and not cell) or (2 <= j < 2 + n_a and cell == missing):
                continue
            try:
                kind(cell)
            except ValueError:
                return (f"{where}: data sample {i}, field {j + 1} ({what}): {cell[:20]!r} is not "
                        f"{'an integer' if kind is int else 'a number'}")
    return None


def _split_cff(path: Path, data: bytes) -> tuple[bytes, bytes, str | None]:
    """The CFG and DAT sections of a ``.cff`` and the DAT section's format."""
    sections = []
    for m in _CFF_HEADER.finditer(data):
        sections.append(m)
        if m.group(1).upper() == b"DAT" and (m.group(2) or b"ASCII").upper() != b"ASCII":
            break  # binary data follow: no header can be looked for in them
    kinds = [s.group(1).upper() for s in sections]
    if b"CFG" not in kinds:
        raise RecordingError(f"{path}: not a COMTRADE .cff file: no '--- file type: CFG ---'")
    if b"DAT" not in kinds:
        raise RecordingError(f"{path}: the .cff has no '--- file type: DAT ... ---' section")

    def body(i: int) -> bytes:
        start = sections[i].end()
        start += 2 if data[start : start + 2] == b"\r\n" else 1 if data[start : start + 1] in b"\r\n" else 0
        end = sections[i + 1].start() if i + 1 < len(sections) else len(data)
        return data[start:end]

    cfg = body(kinds.index(b"CFG"))
    i = kinds.index(b"DAT")
    fmt = (sections[i].group(2) or b"").decode("ascii").upper() or None
    dat = body(i)
    if sections[i].group(3) is not None and fmt != "ASCII":
        dat = dat[: int(sections[i].group(3))]
    return cfg, dat, fmt


# ----------------------------------------------------------------- the reader


def read_comtrade(
    path: Path, wanted: Collection[str] | None = None, encoding: str | None = None
) -> RawRecording:
    """Read a COMTRADE recording (see the module's description).

    Parameters
    ----------
    path : Path
        The ``.cfg``, the ``.dat`` (the ``.cfg`` beside it is read) or a ``.cff``.
    wanted : collection of str, optional
        The analog channels the plan maps: they choose the text encoding, and a problem in
        one of them is an error (in another channel, a note).
    encoding : str, optional
        The ``.cfg``'s text encoding; detected if absent.
    """
    import comtrade  # the PyPI package, not this module

    cfg_path, dat_path = comtrade_files(path)
    check_file(cfg_path, "COMTRADE configuration")
    if dat_path is not None and cfg_path.stat().st_size > MAX_CFG_BYTES:
        raise RecordingError(
            f"{cfg_path}: {cfg_path.stat().st_size / 2**20:.0f} MB is not a COMTRADE "
            f"configuration (a cfg is text of a few kB)"
        )
    data = cfg_path.read_bytes()
    if dat_path is None:  # .cff: its CFG and DAT sections
        kind = describe_content(data[:4096])
        if kind not in ("text", "binary data"):
            raise RecordingError(f"{cfg_path}: not a COMTRADE .cff file: it looks like {kind}")
        cfg_bytes, dat_bytes, dat_fmt = _split_cff(cfg_path, data)
        dat_where = cfg_path
    else:
        cfg_bytes, dat_fmt, dat_where = data, None, dat_path
    kind = describe_content(cfg_bytes[:4096])
    if kind != "text":
        raise RecordingError(
            f"{cfg_path}: not a COMTRADE configuration (text) file: it looks like {kind}"
        )
    decoded = decode_text(cfg_path, cfg_bytes, wanted, analog_names, encoding)
    layout = check_cfg(cfg_path, decoded.text)
    if dat_path is not None:
        if not dat_path.exists():
            raise RecordingError(
                f"{cfg_path}: the COMTRADE data file {dat_path.name} is not beside it"
            )
        check_file(dat_path, "COMTRADE data")
        dat_bytes = dat_path.read_bytes()
    elif dat_fmt is not None and dat_fmt != layout.data_format:
        raise RecordingError(
            f"{cfg_path}: the .cff's DAT section says {dat_fmt}, its CFG section "
            f"{layout.data_format}"
        )
    content, dat_notes = _dat_content(dat_where, dat_bytes, layout)

    rec = comtrade.Comtrade(ignore_warnings=True, use_numpy_arrays=True, use_double_precision=True)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            rec.read(layout.package_text, content)
    except Exception as err:  # the package raises bare ValueError, IndexError, struct errors
        where = None
        if isinstance(content, str):
            names = [line.split(",")[1].strip() for line in
                     decoded.text.splitlines()[2 : 2 + layout.analog_count]]
            where = _ascii_problem(dat_where, content.splitlines(), layout, names)
        raise RecordingError(
            where or f"{cfg_path}: cannot read the COMTRADE record: {type(err).__name__}: {err}"
        ) from None

    notes: list[str] = [
        f"COMTRADE {layout.rev_year} {layout.data_format}, {layout.analog_count} analog channels"
    ]
    if decoded.note:
        notes.append(decoded.note)
    notes += layout.notes + dat_notes
    time_s = np.asarray(rec.time, dtype=float)[: layout.total_samples].copy()
    analog = rec.cfg.analog_channels
    wanted_set = set(wanted or ())
    dups = duplicated(cfg_path, [ch.name for ch in analog], wanted_set, "analog channel")
    left_out = [f"{name!r} (analog channels {', '.join(map(str, ks))}: one name)"
                for name, ks in dups.items()]
    channels: dict[str, np.ndarray] = {}
    units: dict[str, str | None] = {}
    secondary = []
    for k, (ch, values) in enumerate(zip(analog, rec.analog, strict=True), start=1):
        if ch.name in dups:
            continue
        problem = None
        if ch.a == 0:
            problem = f"has the multiplier a = 0: every sample reads as b = {ch.b:g}"
        elif ch.pors.strip().upper() == "S" and (ch.secondary == 0 or ch.primary == 0):
            problem = (f"holds secondary values (S) but its ratio is "
                       f"{ch.primary:g}/{ch.secondary:g}")
        if problem:
            if ch.name in wanted_set:
                raise RecordingError(
                    f"{cfg_path}: channel {ch.name!r} (analog channel {k}) {problem}; expected "
                    f"a channel with a non-zero multiplier and ratio"
                )
            left_out.append(f"{ch.name!r} (analog channel {k}: {problem.split(':')[0]})")
            continue
        v = np.asarray(values, dtype=float)[: time_s.size].copy()
        if ch.pors.strip().upper() == "S":
            v *= ch.primary / ch.secondary
            secondary.append(f"{ch.name} x {ch.primary:g}/{ch.secondary:g}")
        if ch.skew:
            v = np.interp(time_s, time_s + ch.skew * 1e-6, v)
        channels[ch.name] = v
        units[ch.name] = ch.uu.strip() or None
    if left_out:
        notes.append("left out, not mapped: " + "; ".join(left_out))
    if secondary:
        notes.append("secondary values converted to primary: " + ", ".join(secondary))

    trigger = None
    if layout.has_timestamps:
        trigger = float(time_s[0] + rec.trigger_time)
        if rec.trigger_time < 0:
            notes.append(f"the trigger time stamp is {-rec.trigger_time:.6g} s before the start "
                         f"time stamp (the first sample)")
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
        trigger_time_s=trigger, notes=notes, encoding=decoded.encoding,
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
