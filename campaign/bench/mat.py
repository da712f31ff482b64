"""MATLAB ``.mat`` recordings as RT-LAB and Simulink write them.

Versions: 4 and 5-7 through :func:`scipy.io.loadmat`; 7.3 (HDF5) through h5py. Layouts:

(a) **vectors**: a time vector (``time``, ``time_s``, ``t``, ``tout``... or the recording's
    ``time_channel``) and one array per signal of the same length. A 2-D array with one side
    of that length (Simulink's ``yout``) gives the channels ``yout[1]``, ``yout[2]``...
(b) **matrix with a time row**: one 2-D matrix whose first row is time and the other rows
    signals (RT-LAB's OpWriteFile, e.g. ``opvar``); the channels are ``opvar[2]``,
    ``opvar[3]``..., 1-based like MATLAB, time being ``opvar[1]``. A matrix with time in
    its first column (and more rows than columns) reads the same way by columns.
(c) Simulink's **structure with time**: ``var.time`` and ``var.signals`` (one or several),
    each with ``values`` (n or n x m) and ``label``; the channels are named by their label
    (``label[k]`` for a multi-column signal), or by the variable when the label is empty.

The time axis is never guessed among several: without the recording's ``time_channel`` and
without a variable named like a time, it is the only increasing vector or matrix row on
which every mapped channel lies (see :func:`read_mat`); otherwise the error lists the
candidates. Variables that cannot serve (strings, cells, objects, complex numbers, or v7.3
datasets that cannot be read) are listed and ignored; a variable whose declared size is far
beyond what the file can hold is refused before anything is allocated.
"""

from __future__ import annotations

import faulthandler
import math
import os
import re
import signal
import time
import warnings
from collections.abc import Collection
from pathlib import Path

import numpy as np

from ..errors import RecordingError
from .base import RawRecording, check_time, describe_content

_TIME_VAR = re.compile(r"^(t|t_s|time|time_s|times|tout)$", re.IGNORECASE)
_INDEXED = re.compile(r"^(\w+)\[(\d+)\]$")


# ----------------------------------------------------------------- loading

MAX_EXPANSION = 200
"""A variable may hold this many times the file's size in memory (compression)..."""
MIN_LIMIT_BYTES = 256 * 2**20
"""...and at least this much: beyond both, its declared size is not believed."""
PROBE_S = 30.0
PROBE_S_PER_MB = 2.0
"""How long a MAT v5 file may take to read before it counts as a hang [s, s per MB]."""
_NUMERIC_CLASSES = {"double", "single", "logical", "int8", "uint8", "int16", "uint16", "int32",
                    "uint32", "int64", "uint64"}
_CLASS_BYTES = {"double": 8, "int64": 8, "uint64": 8, "single": 4, "int32": 4, "uint32": 4,
                "int16": 2, "uint16": 2, "char": 2, "int8": 1, "uint8": 1, "logical": 1}


class _Unreadable:
    """A variable the file holds but that cannot be read (listed, never used)."""

    def __init__(self, why: str):
        self.why = why


def _size_limit(path: Path) -> int:
    return max(MIN_LIMIT_BYTES, MAX_EXPANSION * path.stat().st_size)


def _too_big(path: Path, name: str, shape, itemsize: int) -> RecordingError | None:
    nbytes = math.prod(int(d) for d in shape) * itemsize
    if nbytes <= _size_limit(path):
        return None
    return RecordingError(
        f"{path}: variable {name!r} declares {'x'.join(map(str, shape))} values "
        f"({nbytes / 2**20:.0f} MB) in a file of {path.stat().st_size / 1024:.0f} kB: more than "
        f"it can hold (corrupt file?); not read"
    )


def _load_v73(path: Path) -> dict:
    import h5py

    def value(f, obj, name):
        if isinstance(obj, h5py.Group):
            return {k: value(f, obj[k], k) for k in obj if not k.startswith("#")}
        attrs = obj.attrs
        cls = attrs.get("MATLAB_class", b"double")
        cls = cls.decode() if isinstance(cls, bytes) else str(cls)
        if attrs.get("MATLAB_empty", 0):
            return "" if cls == "char" else np.zeros(0)
        if "MATLAB_object_decode" in attrs or cls not in _NUMERIC_CLASSES | {"char", "cell"}:
            return _Unreadable(f"MATLAB class {cls}")  # string, table, timeseries objects...
        if obj.dtype.kind not in "biufO" and h5py.check_dtype(ref=obj.dtype) is None:
            return _Unreadable(f"HDF5 type {obj.dtype}")  # complex numbers, compounds
        err = _too_big(path, name, obj.shape, obj.dtype.itemsize)
        if err is not None:
            raise err
        data = obj[()]
        if h5py.check_dtype(ref=obj.dtype) is not None:
            items = [value(f, f[r], name) for r in np.asarray(data).T.flat]
            return items[0] if len(items) == 1 else items
        if cls == "char":
            return "".join(chr(c) for c in np.asarray(data).T.flatten())
        arr = np.asarray(data)
        if arr.dtype.kind not in "biuf":
            return _Unreadable(f"HDF5 type {arr.dtype}")
        return np.squeeze(arr.T) if arr.ndim else arr

    out = {}
    with h5py.File(path, "r") as f:
        for k in f:
            if k.startswith("#"):
                continue
            try:
                out[k] = value(f, f[k], k)
            except RecordingError:
                raise
            except Exception as err:  # a broken reference, an unknown filter...
                out[k] = _Unreadable(f"{type(err).__name__}: {err}")
    return out


def _read_v5(path: Path) -> dict:
    """scipy's reading of a v4-v7 MAT-file, once every variable's declared size is believable."""
    import scipy.io

    for name, shape, cls in scipy.io.whosmat(path):
        err = _too_big(path, name, shape, _CLASS_BYTES.get(cls, 0))
        if err is not None:
            raise err
    return scipy.io.loadmat(path, simplify_cells=True)


def _probe(path: Path) -> None:
    """Read the file once in a forked child: scipy's MAT v5 reader ends the process (SIGSEGV,
    SIGBUS) on some corrupt files (a data tag of an unknown type, a complex flag without its
    imaginary part...); a crash or a hang of the child is an error here instead.

    Where ``os.fork`` does not exist (Windows) the file is read without this guard.
    """
    if not hasattr(os, "fork"):
        return
    import scipy.io  # noqa: F401 - imported before the fork, not in the child

    pid = os.fork()
    if pid == 0:  # the child: read, and leave without cleaning up the parent's state
        try:
            faulthandler.disable()  # a crash here is reported by the parent, in one line
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.dup2(devnull, 2)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                _read_v5(path)
        except BaseException:  # the parent reads it again and reports
            pass
        finally:
            os._exit(0)
    limit_s = PROBE_S + PROBE_S_PER_MB * path.stat().st_size / 2**20
    start = time.monotonic()
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        if time.monotonic() - start > limit_s:
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            raise RecordingError(
                f"{path}: scipy does not finish reading the MAT-file in {limit_s:.0f} s: corrupt?"
            )
        time.sleep(0.002)
    if os.WIFSIGNALED(status):
        raise RecordingError(
            f"{path}: the MAT-file is corrupt: scipy's reader crashes on it "
            f"({signal.Signals(os.WTERMSIG(status)).name})"
        )


def load_variables(path: Path) -> tuple[dict, str, list[str]]:
    """The variables of a MAT-file (structs as dicts, vectors squeezed), its version and the
    reader's warnings.

    A variable whose declared size is far beyond what the file can hold is refused before
    anything is allocated; one that cannot be read is kept as unreadable (listed, not used).
    """
    with open(path, "rb") as fh:
        head = fh.read(1024)
    kind = describe_content(head)
    if head[512:516] == b"\x89HDF" or head.startswith(b"\x89HDF"):
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                variables = _load_v73(path)
            return variables, "7.3", _warned(caught)
        except RecordingError:
            raise
        except Exception as err:  # h5py raises OSError, KeyError...
            raise RecordingError(
                f"{path}: cannot read the MATLAB v7.3 (HDF5) file: {type(err).__name__}: {err}"
            ) from None
    if kind == "text":
        raise RecordingError(f"{path}: not a MAT-file: it is text (a CSV renamed .mat?)")
    if kind not in ("a MATLAB MAT-file", "binary data"):
        raise RecordingError(f"{path}: not a MAT-file: it looks like {kind}")

    _probe(path)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            data = _read_v5(path)
    except RecordingError:
        raise
    except NotImplementedError as err:  # v7.3 without the HDF5 signature where expected
        raise RecordingError(f"{path}: cannot read the MAT-file: {err}") from None
    except Exception as err:  # scipy raises ValueError, TypeError, struct.error...
        raise RecordingError(
            f"{path}: not a MAT-file scipy can read ({type(err).__name__}: {err})"
        ) from None
    version = "5" if kind == "a MATLAB MAT-file" else "4"
    return {k: v for k, v in data.items() if not k.startswith("__")}, version, _warned(caught)


def _warned(caught) -> list[str]:
    return list(dict.fromkeys(f"the reader warns: {w.message}" for w in caught))


# ----------------------------------------------------------------- layouts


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


def _describe(v) -> str:
    """A variable's kind and shape for the messages (``'301'``, ``'3x301'``, ``'struct'``)."""
    if isinstance(v, dict):
        return "struct"
    if isinstance(v, str):
        return "char"
    if isinstance(v, _Unreadable):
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


def read_mat(
    path: Path, time_channel: str | None = None, wanted: Collection[str] | None = None
) -> RawRecording:
    """Read a MAT-file recording (see the module's description for the layouts).

    The time axis is the recording's ``time_channel``; else the one variable named like a
    time (``t``, ``time``, ``tout``...); else a Simulink structure's ``time``; else, when
    exactly one increasing vector or matrix row has every mapped channel on it (of its
    length), that one, with a note. Several such candidates, or none, are an error that lists
    them: a time axis is never guessed among several.
    """
    variables, version, warned = load_variables(path)
    if not variables:
        raise RecordingError(f"{path}: the MAT-file holds no variables")
    listing = ", ".join(f"{k} ({_describe(v)})" for k, v in variables.items())
    want = list(wanted or [])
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
    time_s, channels, tlabel = layout.time_s, layout.channels, layout.label
    check_time(path, time_s, f"time {tlabel!r}")
    if not channels:
        raise RecordingError(
            f"{path}: no signal of the time's length ({time_s.size}) besides {tlabel!r}; "
            f"variables: {listing}"
        )
    for w in want:
        if w not in channels:
            base = _INDEXED.match(w).group(1) if _INDEXED.match(w) else w
            if base in variables and _numeric(variables[base]) is not None:
                raise RecordingError(
                    f"{path}: channel {w!r} is not on the time {tlabel!r} ({time_s.size} "
                    f"samples): {base!r} is {_describe(variables[base])}; give the recording's "
                    f"time_channel"
                )
    notes = [f"MAT v{version}: time {tlabel!r} ({layout.how}), {len(channels)} channels"
             + (f" (ignored: {', '.join(layout.ignored)})" if layout.ignored else ""), *warned]
    return RawRecording(
        path=path, format="mat", time_s=time_s, channels=channels,
        units=dict.fromkeys(channels), trigger_time_s=None, notes=notes,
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
                + (f"an increasing time row or column of the {_describe(matrix)} matrix {name!r}"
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
