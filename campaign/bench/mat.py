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
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import RecordingError
from .recording import RawRecording, check_time, describe_content

_TIME_VAR = re.compile(r"^(t|t_s|time|time_s|times|tout)$", re.IGNORECASE)
_INDEXED = re.compile(r"^(\w+)\[(\d+)\]$")


# ----------------------------------------------------------------- loading


def _load_v73(path: Path) -> dict:
    import h5py

    def value(f, obj):
        if isinstance(obj, h5py.Group):
            return {k: value(f, obj[k]) for k in obj if not k.startswith("#")}
        attrs = obj.attrs
        cls = attrs.get("MATLAB_class", b"double")
        cls = cls.decode() if isinstance(cls, bytes) else str(cls)
        if attrs.get("MATLAB_empty", 0):
            return "" if cls == "char" else np.zeros(0)
        data = obj[()]
        if h5py.check_dtype(ref=obj.dtype) is not None:
            items = [value(f, f[r]) for r in np.asarray(data).T.flat]
            return items[0] if len(items) == 1 else items
        if cls == "char":
            return "".join(chr(c) for c in np.asarray(data).T.flatten())
        arr = np.asarray(data)
        if arr.dtype.kind not in "biuf":
            return None
        return np.squeeze(arr.T) if arr.ndim else arr

    with h5py.File(path, "r") as f:
        return {k: value(f, f[k]) for k in f if not k.startswith("#")}


def load_variables(path: Path) -> tuple[dict, str]:
    """The variables of a MAT-file (structs as dicts, vectors squeezed) and its version."""
    with open(path, "rb") as fh:
        head = fh.read(1024)
    kind = describe_content(head)
    if head[512:516] == b"\x89HDF" or head.startswith(b"\x89HDF"):
        try:
            return _load_v73(path), "7.3"
        except Exception as err:  # h5py raises OSError, KeyError...
            raise RecordingError(
                f"{path}: cannot read the MATLAB v7.3 (HDF5) file: {type(err).__name__}: {err}"
            ) from None
    if kind == "text":
        raise RecordingError(f"{path}: not a MAT-file: it is text (a CSV renamed .mat?)")
    if kind not in ("a MATLAB MAT-file", "binary data"):
        raise RecordingError(f"{path}: not a MAT-file: it looks like {kind}")
    import scipy.io

    try:
        data = scipy.io.loadmat(path, simplify_cells=True)
    except NotImplementedError as err:  # v7.3 without the HDF5 signature where expected
        raise RecordingError(f"{path}: cannot read the MAT-file: {err}") from None
    except Exception as err:  # scipy raises ValueError, TypeError, struct.error...
        raise RecordingError(
            f"{path}: not a MAT-file scipy can read ({type(err).__name__}: {err})"
        ) from None
    version = "5" if kind == "a MATLAB MAT-file" else "4"
    return {k: v for k, v in data.items() if not k.startswith("__")}, version


# ----------------------------------------------------------------- layouts


def _numeric(v) -> np.ndarray | None:
    if isinstance(v, np.ndarray) and v.dtype.kind in "biuf" and v.size > 0:
        return v.astype(float)
    return None


def _increasing(v: np.ndarray) -> bool:
    return v.size >= 2 and bool(np.all(np.diff(v) > 0))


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


def _struct_channels(name: str, v: dict, n: int) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for k, s in enumerate(_struct_signals(v)):
        values = _numeric(np.asarray(s["values"]))
        if values is None:
            continue
        label = s.get("label", "")
        label = label if isinstance(label, str) and label.strip() else name
        if len(_struct_signals(v)) > 1 and label == name:
            label = f"{name}.signals({k + 1})"
        if values.ndim == 1:
            if values.size == n:
                out[label] = values
        elif values.ndim == 2 and values.shape[0] == n:
            for j in range(values.shape[1]):
                out[f"{label}[{j + 1}]"] = values[:, j]
    return out


def _vectors(path, variables, tname, time_s) -> tuple[dict, list[str]]:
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
        elif _struct_signals(v) is not None:
            st = _numeric(np.asarray(v["time"]))
            st = st if st is not None else time_s
            for key, values in _struct_channels(name, v, st.size).items():
                channels[key] = values if st is time_s or np.array_equal(st, time_s) else (
                    np.interp(time_s, st, values)
                )
        else:
            ignored.append(name)
    return channels, ignored


def _matrix_orientation(v: np.ndarray, index: int) -> np.ndarray | None:
    """The matrix as rows of signals, with time in row ``index`` (0-based), or None."""
    if v.ndim != 2 or min(v.shape) < 2:
        return None
    rows_first = v.shape[0] <= v.shape[1]
    for m in (v, v.T) if rows_first else (v.T, v):
        if index < m.shape[0] and _increasing(m[index]):
            return m
    return None


def read_mat(path: Path, time_channel: str | None = None) -> RawRecording:
    """Read a MAT-file recording (see the module's description for the layouts)."""
    variables, version = load_variables(path)
    if not variables:
        raise RecordingError(f"{path}: the MAT-file holds no variables")
    listing = ", ".join(
        f"{k} ({'struct' if isinstance(v, dict) else 'x'.join(map(str, np.shape(v))) or 'scalar'})"
        for k, v in variables.items()
    )
    notes = []
    matrix = None
    tname = None
    time_s = None
    if time_channel is not None:
        m = _INDEXED.match(time_channel)
        if m and _numeric(variables.get(m.group(1))) is not None:
            matrix, index = m.group(1), int(m.group(2)) - 1
        elif "." in time_channel and isinstance(variables.get(time_channel.split(".")[0]), dict):
            tname = time_channel.split(".")[0]
            time_s = _numeric(np.asarray(variables[tname].get("time", [])))
        elif time_channel in variables and _numeric(variables[time_channel]) is not None:
            tname = time_channel
            time_s = _numeric(variables[tname])
        if matrix is None and time_s is None:
            raise RecordingError(
                f"{path}: time channel {time_channel!r} not found; variables: {listing}"
            )
    else:
        named = [k for k, v in variables.items() if _TIME_VAR.match(k) and _numeric(v) is not None
                 and _numeric(v).ndim == 1]
        structs = [k for k, v in variables.items() if _struct_signals(v) is not None
                   and _numeric(np.asarray(v["time"])) is not None]
        matrices = [k for k, v in variables.items() if _numeric(v) is not None
                    and _matrix_orientation(_numeric(v), 0) is not None]
        if len(named) == 1:
            tname, time_s = named[0], _numeric(variables[named[0]])
        elif len(named) > 1:
            raise RecordingError(
                f"{path}: several time vectors ({', '.join(named)}); give the recording's "
                f"time_channel"
            )
        elif structs:
            tname = structs[0]
            time_s = _numeric(np.asarray(variables[tname]["time"]))
        elif len(matrices) == 1:
            matrix, index = matrices[0], 0
        else:
            raise RecordingError(
                f"{path}: no time vector, Simulink structure with time or matrix with a time row"
                + (f" (several matrices: {', '.join(matrices)})" if matrices else "")
                + f"; give the recording's time_channel; variables: {listing}"
            )
    if matrix is not None:
        rows = _matrix_orientation(_numeric(variables[matrix]), index)
        if rows is None:
            raise RecordingError(
                f"{path}: {matrix}[{index + 1}] is not an increasing time row or column of the "
                f"{'x'.join(map(str, np.shape(variables[matrix])))} matrix {matrix!r}"
            )
        time_s = rows[index].copy()
        channels = {f"{matrix}[{i + 1}]": rows[i].copy() for i in range(rows.shape[0]) if i != index}
        tlabel = f"{matrix}[{index + 1}]"
        notes.append(f"MAT v{version}: matrix {matrix!r} with time in {tlabel}")
    else:
        if time_s is None or time_s.ndim != 1:
            raise RecordingError(f"{path}: the time of {tname!r} is not a vector; variables: {listing}")
        tlabel = tname if isinstance(variables[tname], np.ndarray) else f"{tname}.time"
        if isinstance(variables[tname], dict):
            channels = _struct_channels(tname, variables[tname], time_s.size)
            rest, ignored = _vectors(path, {k: v for k, v in variables.items() if k != tname},
                                     None, time_s)
            channels.update(rest)
        else:
            channels, ignored = _vectors(path, variables, tname, time_s)
        notes.append(f"MAT v{version}: time {tlabel!r}, {len(channels)} channels"
                     + (f" (ignored: {', '.join(ignored)})" if ignored else ""))
    check_time(path, time_s, f"time {tlabel!r}")
    if not channels:
        raise RecordingError(
            f"{path}: no signal of the time's length ({time_s.size}) besides {tlabel!r}; "
            f"variables: {listing}"
        )
    return RawRecording(
        path=path, format="mat", time_s=time_s, channels=channels,
        units=dict.fromkeys(channels), trigger_time_s=None, notes=notes,
    )
