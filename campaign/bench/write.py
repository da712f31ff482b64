"""Writers of bench recordings: CSV, COMTRADE (IEEE C37.111) and MAT (v5 and v7.3).

They make the example bench data and the round-trip tests; the readers read back what they
write. The ``comtrade`` package only reads, so :func:`write_comtrade` writes the standard
itself: a ``.cfg`` and a ``.dat`` with integer samples and the ``a``/``b`` scaling of each
channel chosen to span its range (ASCII, BINARY, BINARY32) or 32-bit floats (FLOAT32).
"""

from __future__ import annotations

import datetime as _dt
import math
import re
from pathlib import Path

import numpy as np

_IDENTIFIER = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,62}$")
# largest |integer| of a data value, and the missing-value code (C37.111-1999/2013)
_INT_RANGE = {"ASCII": (99998, 99999), "BINARY": (32767, -32768), "BINARY32": (2147483647, -2147483648)}


def _as_arrays(time_s, channels) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    t = np.asarray(time_s, dtype=float)
    if t.ndim != 1 or t.size < 1:
        raise ValueError(f"time_s must be a non-empty vector (got shape {t.shape})")
    out = {}
    for name, v in channels.items():
        a = np.asarray(v, dtype=float)
        if a.shape != t.shape:
            raise ValueError(f"channel {name!r} has shape {a.shape}, time_s {t.shape}")
        out[name] = a
    return t, out


# ----------------------------------------------------------------- CSV


def write_csv(
    path,
    time_s,
    channels: dict,
    units: dict | None = None,
    delimiter: str = ";",
    decimal: str = ",",
    time_name: str = "time_s",
    digits: int = 12,
) -> Path:
    """Write a recording as CSV: a header, a unit row if ``units`` is given, the samples.

    Parameters
    ----------
    path : str or Path
    time_s : array
        Time [s].
    channels : dict of array
        Channel name -> values.
    units : dict, optional
        Channel name -> unit; writes a unit row (``s`` for the time).
    delimiter : str
        Field delimiter (``';'``, ``','``, ``'\\t'``...).
    decimal : {',', '.'}
        Decimal mark; a comma needs a delimiter that is not one.
    time_name : str
        Name of the time column.
    digits : int
        Significant digits of the values.
    """
    if decimal not in (",", "."):
        raise ValueError(f"decimal must be ',' or '.' (got {decimal!r})")
    if delimiter == decimal:
        raise ValueError(f"the delimiter and the decimal mark are both {delimiter!r}")
    t, ch = _as_arrays(time_s, channels)
    names = [time_name, *ch]
    for name in names:
        if delimiter in name or "\n" in name:
            raise ValueError(f"channel name {name!r} contains the delimiter or a newline")
    cols = [np.char.mod(f"%.{digits}g", c) for c in (t, *ch.values())]
    if decimal == ",":
        cols = [np.char.replace(c, ".", ",") for c in cols]
    lines = [delimiter.join(names)]
    if units is not None:
        lines.append(delimiter.join(["s", *(str(units.get(k) or "") for k in ch)]))
    lines.extend(delimiter.join(row) for row in zip(*cols, strict=True))
    path = Path(path)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


# ----------------------------------------------------------------- COMTRADE


def _rate_segments(t: np.ndarray) -> list[tuple[float, int]] | None:
    """``(rate_hz, last sample number)`` of each run of equal steps, or None if irregular.

    As C37.111 numbers them: the step into sample k is at the rate of k's segment.
    """
    if t.size < 2:
        return [(1.0, t.size)]
    dt = np.diff(t)
    if np.any(dt <= 0):
        raise ValueError("time_s must increase strictly")
    segments: list[list[float]] = []  # [step, last sample number]
    for k, step in enumerate(dt):
        if segments and abs(step - segments[-1][0]) <= 1e-6 * segments[-1][0]:
            segments[-1][1] = k + 2
        else:
            segments.append([step, k + 2])
        if len(segments) > 16:
            return None
    return [(1.0 / step, int(last)) for step, last in segments]


def _stamp(ts: _dt.datetime) -> str:
    return ts.strftime("%d/%m/%Y,%H:%M:%S.%f")


def write_comtrade(
    path_cfg,
    time_s,
    channels: dict,
    units: dict | None = None,
    station_name: str = "campaign",
    rev_year: int = 1999,
    data_format: str = "ASCII",
    trigger_time_s: float | None = None,
    primary_secondary: str = "P",
    ratios: dict | None = None,
    rec_dev_id: str = "bench",
    line_frequency_hz: float = 60.0,
    start_timestamp: _dt.datetime | None = None,
    encoding: str = "utf-8",
) -> tuple[Path, Path]:
    """Write a COMTRADE ``.cfg``/``.dat`` pair (IEEE C37.111-1999 or -2013).

    Parameters
    ----------
    path_cfg : str or Path
        The ``.cfg`` to write; the ``.dat`` goes beside it.
    time_s : array
        Time [s]. Runs of equal steps become the sample rates (up to 16; beyond, the
        timestamps carry the time, ``nrates = 0``).
    channels : dict of array
        Analog channel name (``ch_id``) -> primary values; NaN is written as missing.
    units : dict, optional
        Channel name -> unit (``uu``).
    station_name, rec_dev_id : str
        First line of the cfg.
    rev_year : {1999, 2013}
    data_format : {'ASCII', 'BINARY', 'BINARY32', 'FLOAT32'}
        BINARY32 and FLOAT32 need ``rev_year=2013``.
    trigger_time_s : float, optional
        The trigger on ``time_s`` [s]; the first sample if absent.
    primary_secondary : {'P', 'S'}
        Whether the data hold primary or secondary values. With ``'S'`` each channel is
        written as ``value * secondary / primary`` with its ``ratios``.
    ratios : dict, optional
        Channel name -> ``(primary, secondary)`` transformer ratio factors; (1, 1) if absent.
    line_frequency_hz : float
        Nominal line frequency of the cfg [Hz].
    start_timestamp : datetime, optional
        Time of the first sample; 1 January 2000 00:00 if absent.
    encoding : str
        Text encoding of the cfg (UTF-8 as C37.111-2013 says; ``'cp1251'``, ``'gbk'``... as
        some recorders write).

    Returns
    -------
    (cfg path, dat path)
    """
    rev = str(rev_year)
    if rev not in ("1999", "2013"):
        raise ValueError(f"rev_year must be 1999 or 2013 (got {rev_year!r})")
    fmt = data_format.upper()
    if fmt not in ("ASCII", "BINARY", "BINARY32", "FLOAT32"):
        raise ValueError(f"data_format must be ASCII, BINARY, BINARY32 or FLOAT32 (got {data_format!r})")
    if fmt in ("BINARY32", "FLOAT32") and rev != "2013":
        raise ValueError(f"{fmt} data need rev_year=2013")
    ps = primary_secondary.upper()
    if ps not in ("P", "S"):
        raise ValueError(f"primary_secondary must be 'P' or 'S' (got {primary_secondary!r})")
    t, ch = _as_arrays(time_s, channels)
    units = units or {}
    ratios = ratios or {}
    for name in [station_name, rec_dev_id, *ch, *(str(u) for u in units.values() if u)]:
        if "," in name or "\n" in name:
            raise ValueError(f"COMTRADE names cannot hold commas or newlines: {name!r}")

    t0 = float(t[0])
    segments = _rate_segments(t)
    elapsed_us = (t - t0) * 1e6
    timemult = 1.0
    if elapsed_us[-1] > 4e9:  # the 4-byte timestamp: scale it
        timemult = float(math.ceil(elapsed_us[-1] / 4e9))
    stamps = np.rint(elapsed_us / timemult).astype(np.int64)
    start = start_timestamp or _dt.datetime(2000, 1, 1)
    trig = start + _dt.timedelta(seconds=(trigger_time_s if trigger_time_s is not None else t0) - t0)

    n = t.size
    lines = [f"{station_name},{rec_dev_id},{rev}", f"{len(ch)},{len(ch)}A,0D"]
    samples = []
    for k, (name, v) in enumerate(ch.items(), start=1):
        primary, secondary = (float(x) for x in ratios.get(name, (1.0, 1.0)))
        stored = v * secondary / primary if ps == "S" else v
        finite = stored[np.isfinite(stored)]
        lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 0.0)
        if fmt == "FLOAT32":
            a, b, cmin, cmax = 1.0, 0.0, "-3.4e+38", "3.4e+38"
            x = stored.astype("<f4")  # NaN stays NaN
        else:
            imax, missing = _INT_RANGE[fmt]
            b = (hi + lo) / 2.0
            a = (hi - lo) / (2.0 * imax) if hi > lo else max(abs(b), 1.0) / imax
            a = float(f"{a:.12e}")
            b = float(f"{b:.12e}")
            x = np.clip(np.rint((stored - b) / a), -imax, imax)
            x[~np.isfinite(stored)] = missing
            x = x.astype(np.int64)
            cmin, cmax = str(-imax), str(imax)
        lines.append(
            f"{k},{name},,,{units.get(name) or ''},{a!r},{b!r},0,{cmin},{cmax},"
            f"{primary:g},{secondary:g},{ps}"
        )
        samples.append(x)
    lines.append(f"{line_frequency_hz:g}")
    if segments is None:
        lines += ["0", f"0,{n}"]
    else:
        lines.append(str(len(segments)))
        lines += [f"{rate:.10g},{last}" for rate, last in segments]
    lines += [_stamp(start), _stamp(trig), fmt, f"{timemult:g}"]
    if rev == "2013":
        lines += ["0,0", "0,0"]

    cfg = Path(path_cfg)
    if cfg.suffix.lower() != ".cfg":
        raise ValueError(f"path_cfg must end in .cfg (got {cfg.name!r})")
    dat = cfg.with_suffix(".dat" if cfg.suffix == ".cfg" else ".DAT")
    cfg.write_text("\r\n".join(lines) + "\r\n", encoding=encoding, newline="")
    numbers = np.arange(1, n + 1)
    if fmt == "ASCII":
        cols = [numbers, stamps, *samples]
        text = "\r\n".join(",".join(map(str, row)) for row in zip(*cols, strict=True))
        dat.write_text(text + "\r\n", encoding="ascii", newline="")
    else:
        value = {"BINARY": "<i2", "BINARY32": "<i4", "FLOAT32": "<f4"}[fmt]
        dtype = np.dtype([("n", "<u4"), ("ts", "<u4")]
                         + [(f"a{k}", value) for k in range(len(samples))])
        rec = np.zeros(n, dtype=dtype)
        rec["n"] = numbers
        rec["ts"] = stamps
        for k, x in enumerate(samples):
            rec[f"a{k}"] = x
        dat.write_bytes(rec.tobytes())
    return cfg, dat


# ----------------------------------------------------------------- MAT


def _mat_header(text: str) -> bytes:
    head = text.encode("ascii")[:116].ljust(116, b" ")
    return head + b" " * 8 + b"\x00\x02" + b"IM"


def write_mat(
    path,
    time_s,
    channels: dict,
    layout: str = "vectors",
    v73: bool = False,
    time_name: str = "time",
    matrix_name: str = "opvar",
) -> Path:
    """Write a recording as a MAT-file.

    Parameters
    ----------
    path : str or Path
    time_s : array
        Time [s].
    channels : dict of array
        Channel name (a MATLAB identifier for ``'vectors'``) -> values.
    layout : {'vectors', 'matrix'}
        ``'vectors'``: a column vector ``time_name`` and one per channel; ``'matrix'``: one
        matrix ``matrix_name`` whose row 1 is time and rows 2, 3... the channels in order
        (RT-LAB's OpWriteFile layout; the reader names them ``opvar[2]``...).
    v73 : bool
        Write MATLAB v7.3 (HDF5, through h5py) instead of v5 (scipy).
    """
    if layout not in ("vectors", "matrix"):
        raise ValueError(f"layout must be 'vectors' or 'matrix' (got {layout!r})")
    t, ch = _as_arrays(time_s, channels)
    if layout == "vectors":
        variables = {time_name: t, **ch}
    else:
        variables = {matrix_name: np.vstack([t, *ch.values()])}
    for name in variables:
        if not _IDENTIFIER.match(name):
            raise ValueError(f"{name!r} is not a MATLAB variable name")
    path = Path(path)
    if not v73:
        import scipy.io

        scipy.io.savemat(path, {k: (v[:, None] if v.ndim == 1 else v) for k, v in variables.items()})
        return path
    import h5py

    with h5py.File(path, "w", userblock_size=512, track_order=True) as f:
        for name, v in variables.items():
            # HDF5 holds MATLAB's column-major arrays transposed: an n x 1 column is 1 x n
            data = v[None, :] if v.ndim == 1 else v.T
            ds = f.create_dataset(name, data=np.ascontiguousarray(data, dtype=float))
            ds.attrs["MATLAB_class"] = np.bytes_("double")
    stamp = _dt.datetime.now().strftime("%a %b %d %H:%M:%S %Y")
    header = _mat_header(f"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: {stamp} "
                         f"HDF5 schema 1.00 .")
    with open(path, "r+b") as fh:
        fh.write(header)
    return path
