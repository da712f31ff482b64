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

The file is read here (:func:`load_variables`); the layouts are found among its variables in
:mod:`~campaign.bench.mat_layouts`.
"""

from __future__ import annotations

import faulthandler
import math
import os
import signal
import time
import warnings
from collections.abc import Collection
from pathlib import Path

import numpy as np

from ..errors import RecordingError
from .base import RawRecording, check_time, describe_content
from .mat_layouts import Unreadable, check_mapped, describe, time_axis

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
            return Unreadable(f"MATLAB class {cls}")  # string, table, timeseries objects...
        if obj.dtype.kind not in "biufO" and h5py.check_dtype(ref=obj.dtype) is None:
            return Unreadable(f"HDF5 type {obj.dtype}")  # complex numbers, compounds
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
            return Unreadable(f"HDF5 type {arr.dtype}")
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
                out[k] = Unreadable(f"{type(err).__name__}: {err}")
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


# ----------------------------------------------------------------- the reader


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
    listing = ", ".join(f"{k} ({describe(v)})" for k, v in variables.items())
    want = list(wanted or [])
    layout = time_axis(path, variables, time_channel, want, listing)
    time_s, channels, tlabel = layout.time_s, layout.channels, layout.label
    check_time(path, time_s, f"time {tlabel!r}")
    if not channels:
        raise RecordingError(
            f"{path}: no signal of the time's length ({time_s.size}) besides {tlabel!r}; "
            f"variables: {listing}"
        )
    check_mapped(path, variables, layout, want)
    notes = [f"MAT v{version}: time {tlabel!r} ({layout.how}), {len(channels)} channels"
             + (f" (ignored: {', '.join(layout.ignored)})" if layout.ignored else ""), *warned]
    return RawRecording(
        path=path, format="mat", time_s=time_s, channels=channels,
        units=dict.fromkeys(channels), trigger_time_s=None, notes=notes,
    )
