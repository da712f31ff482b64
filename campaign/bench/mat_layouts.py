"""Where the time and the channels are among a MAT-file's variables.

The variables as :func:`~campaign.bench.mat.load_variables` gives them (structs as dicts,
vectors squeezed, what cannot be read as :class:`Unreadable`) in the layouts that the
description of :mod:`~campaign.bench.mat` lists: vectors on a time vector, a matrix with a
time row or column, a Simulink structure with time. :func:`time_axis` finds the time axis
(never guessed among several); :func:`check_mapped` checks that no mapped channel is a
variable off it.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import RecordingError

_TIME_VAR = re.compile(r"^(t|t_s|time|time_s|times|tout)$", re.IGNORECASE)
_INDEXED = re.compile(r"^(\w+)\[(\d+)\]$")


class Unreadable:
    """A variable the file holds but that cannot be read (listed, never used)."""

    def __init__(self, why: str):
        self.why = why


def _array(v, lists: bool = False) -> np.ndarray | None:
    """``v`` if it is an array (with ``lists``, a list of equal arrays too), else None."""
    if isinstance(v, np.ndarray):
        return v
    if lists and isinstance(v, (list, tuple)):
        try:
            return np.asarray(v)
        except (ValueError, TypeError):  # a list of arrays of several shapes
            return None
    return None


def _numeric(v, lists: bool = False) -> np.ndarray | None:
    """A numeric, non-empty array as floats, or None (a variable that is a cell: None)."""
    a = _array(v, lists)
    if a is not None and a.dtype.kind in "biuf" and a.size > 0:
        return a.astype(float)
    return None


def _vector(v) -> np.ndarray | None:
    a = _numeric(v)
    return a if a is not None and a.ndim == 1 else None


def _increasing(v: np.ndarray) -> bool:
    with np.errstate(invalid="ignore"):  # inf - inf
        return v.size >= 2 and bool(np.all(np.diff(v) > 0))


def describe(v) -> str:
    """A variable's kind and shape for the messages (``'301'``, ``'3x301'``, ``'struct'``)."""
    if isinstance(v, dict):
        return "struct"
    if isinstance(v, str):
        return "char"
    if isinstance(v, Unreadable):
        return f"unreadable: {v.why}"
    if isinstance(v, np.ndarray):
        shape = "x".join(map(str, v.shape))
        kinds = {"O": "cell", "c": "complex", "U": "char", "S": "char", "V": "record"}
        if v.dtype.kind not in "biuf":
            what = type(v).__name__ if type(v) is not np.ndarray else kinds.get(v.dtype.kind, "")
            return f"{what or v.dtype} {shape}".strip()
        return shape or "scalar"
    if isinstance(v, list):
        return f"cell of {len(v)}"
    if isinstance(v, (int, float)):
        return "scalar"
    return type(v).__name__


def _struct_signals(v) -> list[dict] | None:
    """The signals of a Simulink 'structure with time', or None."""
    if not isinstance(v, dict) or "signals" not in v or "time" not in v:
        return None
    sig = v["signals"]
    if isinstance(sig, dict):
        lists = [x for x in sig.values() if isinstance(x, list)]
        if lists and len(lists) == len(sig) and len({len(x) for x in lists}) == 1:
            sig = [dict(zip(sig, vals, strict=True)) for vals in zip(*sig.values(), strict=True)]
        else:
            sig = [sig]
    elif isinstance(sig, np.ndarray) and sig.dtype == object:
        sig = list(sig.flat)
    if not isinstance(sig, list) or not all(isinstance(s, dict) and "values" in s for s in sig):
        return None
    return sig


def _struct_time(v) -> np.ndarray | None:
    if _struct_signals(v) is None:
        return None
    a = _numeric(v["time"], lists=True)
    return a if a is not None and a.ndim == 1 else None


def _struct_channels(name: str, v: dict, n: int) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    signals = _struct_signals(v)
    for k, s in enumerate(signals):
        values = _numeric(s["values"], lists=True)  # a v7.3 struct array's field: a list
        if values is None:
            continue
        label = s.get("label", "")
        label = label if isinstance(label, str) and label.strip() else name
        if len(signals) > 1 and label == name:
            label = f"{name}.signals({k + 1})"
        if values.ndim == 1:
            if values.size == n:
                out[label] = values
        elif values.ndim == 2 and values.shape[0] == n:
            for j in range(values.shape[1]):
                out[f"{label}[{j + 1}]"] = values[:, j]
    return out


def _vectors(variables: dict, tname: str | None, time_s: np.ndarray) -> tuple[dict, list[str]]:
    """The channels on ``time_s``: vectors of its length, sides of 2-D arrays, structures."""
    n = time_s.size
    channels: dict[str, np.ndarray] = {}
    ignored = []
    for name, v in variables.items():
        if name == tname:
            continue
        arr = _numeric(v)
        if arr is not None and arr.ndim == 1 and arr.size == n:
            channels[name] = arr
        elif arr is not None and arr.ndim == 2 and n in arr.shape:
            cols = arr if arr.shape[0] == n else arr.T
            for j in range(cols.shape[1]):
                channels[f"{name}[{j + 1}]"] = cols[:, j]
        elif _struct_time(v) is not None and _increasing(_struct_time(v)):
            st = _struct_time(v)
            same = st.size == n and np.array_equal(st, time_s)
            for key, values in _struct_channels(name, v, st.size).items():
                channels[key] = values if same else np.interp(time_s, st, values)
        else:
            ignored.append(name)
    return channels, ignored


def _matrix_rows(v: np.ndarray, index: int, both: bool = True) -> list[np.ndarray]:
    """The matrix as rows of signals, with time in row ``index`` (0-based) increasing.

    Time along the longer side first (RT-LAB's row of time in a wide matrix, a column in a
    tall one); with ``both``, along the shorter side too. A square matrix has both sides.
    """
    if v.ndim != 2 or min(v.shape) < 2:
        return []
    longer, shorter = (v, v.T) if v.shape[0] <= v.shape[1] else (v.T, v)
    sides = [longer, shorter] if both or v.shape[0] == v.shape[1] else [longer]
    return [m for m in sides if index < m.shape[0] and _increasing(m[index])]


class _Layout:
    """A time axis and the channels on it."""

    def __init__(self, label: str, time_s: np.ndarray, channels: dict, how: str,
                 ignored: list[str] | None = None):
        self.label, self.time_s, self.channels, self.how = label, time_s, channels, how
        self.ignored = ignored or []


def _on_vector(variables: dict, name: str, how: str) -> _Layout:
    time_s = _vector(variables[name])
    channels, ignored = _vectors(variables, name, time_s)
    return _Layout(name, time_s, channels, how, ignored)


def _on_struct(variables: dict, name: str, how: str) -> _Layout:
    time_s = _struct_time(variables[name])
    channels = _struct_channels(name, variables[name], time_s.size)
    rest, ignored = _vectors({k: v for k, v in variables.items() if k != name}, None, time_s)
    channels.update(rest)
    return _Layout(f"{name}.time", time_s, channels, how, ignored)


def _on_matrix(name: str, rows: np.ndarray, index: int, how: str) -> _Layout:
    channels = {f"{name}[{i + 1}]": rows[i].copy() for i in range(rows.shape[0]) if i != index}
    return _Layout(f"{name}[{index + 1}]", rows[index].copy(), channels, how)


def _candidates(variables: dict) -> list[_Layout]:
    """Every time axis a MAT-file could have without a name: each increasing vector, and
    the first row (along the longer side) of each matrix when it increases."""
    out = []
    for name, v in variables.items():
        arr = _numeric(v)
        if arr is None:
            continue
        if arr.ndim == 1 and _increasing(arr):
            out.append(_on_vector(variables, name, "guessed"))
        sides = _matrix_rows(arr, 0, both=False) if arr.ndim == 2 else []
        for rows in sides:
            lay = _on_matrix(name, rows, 0, "guessed")
            if len(sides) > 1:  # a square matrix whose first row and first column increase
                lay.label += " (row)" if rows is arr else " (column)"
            out.append(lay)
    return out


def _fits(layout: _Layout, want: list[str]) -> bool:
    return bool(layout.channels) and all(w in layout.channels for w in want)


def _one(path: Path, layouts: list[_Layout], want: list[str], what: str, listing: str) -> _Layout:
    """The one layout that fits the mapped channels, or an error that lists them all.

    ``what`` names the candidates (``'several time vectors (t, time)'``).
    """
    fit = [lay for lay in layouts if _fits(lay, want)]
    if len(fit) == 1:
        return fit[0]
    on = (f"the mapped channel{'s' if len(want) > 1 else ''} {', '.join(map(repr, want))} on it"
          if want else "a signal of its length")
    if not fit:
        shown = ", ".join(f"{lay.label} ({lay.time_s.size} samples)" for lay in layouts)
        raise RecordingError(
            f"{path}: {what}: {shown}, but none has {on}; give the recording's time_channel; "
            f"variables: {listing}"
        )
    shown = ", ".join(f"{lay.label} ({lay.time_s.size} samples)" for lay in fit)
    raise RecordingError(
        f"{path}: {what}: {shown}, and each has {on}: cannot tell which is the time; give the "
        f"recording's time_channel"
    )


def time_axis(
    path: Path, variables: dict, time_channel: str | None, want: list[str], listing: str
) -> _Layout:
    """The time axis among a MAT-file's variables, with the channels on it.

    In the order :func:`~campaign.bench.mat.read_mat` describes; ``want`` are the mapped
    channels, ``listing`` the variables as the messages list them.
    """
    if time_channel is not None:
        layout = _named_time(path, variables, time_channel, listing)
    else:
        named = [k for k, v in variables.items() if _TIME_VAR.match(k) and _vector(v) is not None]
        structs = [k for k, v in variables.items() if _struct_time(v) is not None]
        if len(named) == 1:
            layout = _on_vector(variables, named[0], "by its name")
        elif len(named) > 1:
            layout = _one(path, [_on_vector(variables, k, "by its name") for k in named], want,
                          f"several time vectors ({', '.join(named)})", listing)
            layout.how = "by its name, the only one that fits the mapped channels"
        elif structs:
            layout = _on_struct(variables, structs[0], "a Simulink structure's time")
        else:
            cands = _candidates(variables)
            if not cands:
                raise RecordingError(
                    f"{path}: no time vector, Simulink structure with time or matrix with a "
                    f"time row (no variable is named like a time, none increases); give the "
                    f"recording's time_channel; variables: {listing}"
                )
            layout = _one(path, cands, want, "no variable is named like a time; the increasing "
                          "vectors and matrix rows", listing)
            layout.how = ("no variable is named like a time: the only increasing vector or "
                          "matrix row" + (" that fits the mapped channels" if want else ""))
    return layout


def check_mapped(path: Path, variables: dict, layout: _Layout, want: list[str]) -> None:
    """Raise if a mapped channel is a numeric variable that is not on the time axis."""
    time_s, channels, tlabel = layout.time_s, layout.channels, layout.label
    for w in want:
        if w not in channels:
            base = _INDEXED.match(w).group(1) if _INDEXED.match(w) else w
            if base in variables and _numeric(variables[base]) is not None:
                raise RecordingError(
                    f"{path}: channel {w!r} is not on the time {tlabel!r} ({time_s.size} "
                    f"samples): {base!r} is {describe(variables[base])}; give the recording's "
                    f"time_channel"
                )


def _named_time(path: Path, variables: dict, time_channel: str, listing: str) -> _Layout:
    """The layout of the recording's ``time_channel``: a vector, ``var[k]``, ``struct.time``."""
    how = "the recording's time_channel"
    m = _INDEXED.match(time_channel)
    if m and _numeric(variables.get(m.group(1))) is not None:
        name, index = m.group(1), int(m.group(2)) - 1
        matrix = _numeric(variables[name])
        rows = _matrix_rows(matrix, index) if index >= 0 else []
        square = matrix.ndim == 2 and matrix.shape[0] == matrix.shape[1]
        if not rows or (square and len(rows) > 1):
            raise RecordingError(
                f"{path}: {time_channel} is not "
                + (f"an increasing time row or column of the {describe(matrix)} matrix {name!r}"
                   if not rows else f"one time axis: both row and column {index + 1} of the "
                   f"square matrix {name!r} increase")
            )
        return _on_matrix(name, rows[0], index, how)
    head = time_channel.split(".")[0]
    if "." in time_channel and _struct_time(variables.get(head)) is not None:
        return _on_struct(variables, head, how)
    if time_channel in variables and _vector(variables[time_channel]) is not None:
        return _on_vector(variables, time_channel, how)
    raise RecordingError(f"{path}: time channel {time_channel!r} not found; variables: {listing}")
