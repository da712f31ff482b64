"""MAT recordings: v5 and v7.3, vectors, matrix with a time row, Simulink structures."""

import os
import struct
import time
import zlib

import h5py
import numpy as np
import pytest
import scipy.io
from numpy.testing import assert_allclose, assert_array_equal

from campaign.bench import read_recording, write_csv, write_mat
from campaign.errors import RecordingError

T = np.arange(0, 5, 0.01)
CH = {"freq": 0.005 * (T >= 2), "P": 75 + 2 * np.sin(T), "gate": 300 + 10 * np.cos(T)}


@pytest.mark.parametrize("v73", [False, True])
def test_vectors(tmp_path, v73):
    path = write_mat(tmp_path / "r.mat", T, CH, "vectors", v73=v73)
    raw = read_recording(path)
    assert raw.format == "mat"
    assert list(raw.channels) == ["freq", "P", "gate"]
    assert raw.units == {"freq": None, "P": None, "gate": None}
    assert_array_equal(raw.time_s, T)
    for k, v in CH.items():
        assert_array_equal(raw.channels[k], v)
    assert raw.notes[0].startswith(f"MAT v{'7.3' if v73 else '5'}: time 'time'")


@pytest.mark.parametrize("v73", [False, True])
def test_matrix_with_a_time_row(tmp_path, v73):
    path = write_mat(tmp_path / "r.mat", T, CH, "matrix", v73=v73)
    raw = read_recording(path)
    assert list(raw.channels) == ["opvar[2]", "opvar[3]", "opvar[4]"]
    assert_array_equal(raw.time_s, T)
    assert_array_equal(raw.channels["opvar[3]"], CH["P"])


def test_v73_is_a_matlab_hdf5_file(tmp_path):
    path = write_mat(tmp_path / "r.mat", T, CH, v73=True)
    assert scipy.io.matlab.matfile_version(path) == (2, 0)
    assert path.read_bytes()[:19] == b"MATLAB 7.3 MAT-file"
    with h5py.File(path) as f:
        assert f["P"].shape == (1, T.size)  # MATLAB's n x 1 column, transposed in HDF5
        assert f["P"].attrs["MATLAB_class"] == b"double"


def test_matrix_by_columns_and_named_time_row(tmp_path):
    data = np.column_stack([T, CH["P"], CH["gate"]])  # time in the first column
    scipy.io.savemat(tmp_path / "c.mat", {"rec": data})
    raw = read_recording(tmp_path / "c.mat")
    assert_array_equal(raw.channels["rec[2]"], CH["P"])
    # time in row 2 of an RT-LAB matrix, named by the recording's time_channel
    scipy.io.savemat(tmp_path / "r.mat", {"opvar": np.vstack([CH["P"], T])})
    raw = read_recording(tmp_path / "r.mat", time_channel="opvar[2]")
    assert list(raw.channels) == ["opvar[1]"]
    assert_array_equal(raw.time_s, T)


def test_simulink_tout_yout(tmp_path):
    scipy.io.savemat(tmp_path / "s.mat", {"tout": T[:, None], "yout": np.c_[CH["P"], CH["gate"]],
                                          "Kp": 2.0})
    raw = read_recording(tmp_path / "s.mat")
    assert list(raw.channels) == ["yout[1]", "yout[2]"]
    assert_array_equal(raw.channels["yout[2]"], CH["gate"])
    assert "ignored: Kp" in raw.notes[0]


def test_simulink_structure_with_time(tmp_path):
    one = {"time": T[:, None], "signals": {"values": np.c_[CH["P"], CH["gate"]], "label": "pg",
                                           "dimensions": 2}, "blockName": "m/Scope"}
    sigs = np.array([(CH["P"][:, None], "P", 1), (CH["gate"][:, None], "", 1)],
                    dtype=[("values", object), ("label", object), ("dimensions", object)])
    two = {"time": T[:, None], "signals": sigs, "blockName": "m/Scope1"}
    scipy.io.savemat(tmp_path / "s.mat", {"ScopeData": one})
    raw = read_recording(tmp_path / "s.mat")
    assert list(raw.channels) == ["pg[1]", "pg[2]"]
    assert_array_equal(raw.channels["pg[2]"], CH["gate"])
    scipy.io.savemat(tmp_path / "s2.mat", {"ScopeData1": two})
    raw = read_recording(tmp_path / "s2.mat")
    assert list(raw.channels) == ["P", "ScopeData1.signals(2)"]
    assert_array_equal(raw.time_s, T)


def test_v73_structure_with_time(tmp_path):
    """A v7.3 struct as MATLAB writes it: groups, uint16 chars, transposed arrays."""
    path = tmp_path / "s.mat"
    with h5py.File(path, "w", userblock_size=512) as f:
        g = f.create_group("ScopeData")
        g.attrs["MATLAB_class"] = np.bytes_("struct")
        g.create_dataset("time", data=T[None, :]).attrs["MATLAB_class"] = np.bytes_("double")
        s = g.create_group("signals")
        s.attrs["MATLAB_class"] = np.bytes_("struct")
        s.create_dataset("values", data=CH["P"][None, :]).attrs["MATLAB_class"] = np.bytes_("double")
        label = np.array([ord(c) for c in "TU_pelec"], dtype=np.uint16)[:, None]
        s.create_dataset("label", data=label).attrs["MATLAB_class"] = np.bytes_("char")
    raw = read_recording(path)
    assert list(raw.channels) == ["TU_pelec"]
    assert_allclose(raw.channels["TU_pelec"], CH["P"])


def test_not_a_mat_file(tmp_path):
    fake = write_csv(tmp_path / "r.csv", T, CH).rename(tmp_path / "r.mat")
    with pytest.raises(RecordingError, match="r.mat: not a MAT-file: it is text \\(a CSV renamed"):
        read_recording(fake)
    fake.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(300))
    with pytest.raises(RecordingError, match="not a MAT-file: it looks like a PNG image"):
        read_recording(fake)
    fake.write_bytes(bytes(range(1, 256)) * 8)
    with pytest.raises(RecordingError, match="not a MAT-file scipy can read"):
        read_recording(fake)
    fake.write_bytes(b"")
    with pytest.raises(RecordingError, match="r.mat: the file is empty"):
        read_recording(fake)


def test_bad_layouts(tmp_path):
    path = tmp_path / "r.mat"
    scipy.io.savemat(path, {"a": np.ones(5), "b": np.ones(7)})
    with pytest.raises(RecordingError, match="no time vector.*variables: a \\(5\\), b \\(7\\)"):
        read_recording(path)
    with pytest.raises(RecordingError, match="time channel 'clock' not found; variables: a"):
        read_recording(path, time_channel="clock")
    scipy.io.savemat(path, {"t": np.r_[0.0, 0.1, 0.1, 0.3], "x": np.ones(4)})
    with pytest.raises(RecordingError, match="time 't' is duplicated: sample 3 repeats t = 0.1 s"):
        read_recording(path)
    scipy.io.savemat(path, {"t": np.r_[0.0, 0.1, 0.2, 0.3], "x": np.ones(5)})
    with pytest.raises(RecordingError, match="no signal of the time's length \\(4\\)"):
        read_recording(path)
    scipy.io.savemat(path, {"t": np.arange(3.0), "time": np.arange(3.0), "x": np.ones(3)})
    with pytest.raises(RecordingError, match="several time vectors \\(t, time\\)"):
        read_recording(path)
    scipy.io.savemat(path, {"opvar": np.vstack([np.ones(9), np.arange(9.0)])})
    with pytest.raises(RecordingError, match="opvar\\[1\\] is not an increasing time row"):
        read_recording(path, time_channel="opvar[1]")


# ----------------------------------------------------------------- time axes are never guessed

TAU = np.arange(301) / 10.0
SIG = {"P": 75 + 2 * np.sin(TAU), "gate": 300 + 10 * np.cos(TAU)}


def test_the_only_increasing_vector_that_carries_the_mapped_channels(tmp_path):
    path = tmp_path / "r.mat"
    # y: two signals as rows; its first column [0.2, 1.45749] increases (a 0.79549 Hz "time")
    y = np.vstack([0.2 + 0.01 * np.sin(TAU), 1.45749 + 0.0 * TAU])
    scipy.io.savemat(path, {"y": y, "tau": TAU[:, None], **{k: v[:, None] for k, v in SIG.items()}})
    raw = read_recording(path, channels=["P", "y[2]"])
    assert_array_equal(raw.time_s, TAU)
    assert_array_equal(raw.channels["y[2]"], y[1])
    assert_array_equal(raw.channels["P"], SIG["P"])
    assert "time 'tau' (no variable is named like a time: the only increasing vector or matrix " \
           "row that fits the mapped channels)" in raw.notes[0]


def test_several_fitting_time_axes_are_refused_with_the_candidates(tmp_path):
    path = tmp_path / "r.mat"
    scipy.io.savemat(path, {"tau": TAU, "n": np.arange(1.0, 302.0), **SIG})
    with pytest.raises(RecordingError, match="r.mat: no variable is named like a time; the "
                       "increasing vectors and matrix rows: tau \\(301 samples\\), n \\(301 "
                       "samples\\), and each has the mapped channel 'P' on it: cannot tell which "
                       "is the time; give the recording's time_channel"):
        read_recording(path, channels=["P"])
    raw = read_recording(path, time_channel="tau", channels=["P"])
    assert_array_equal(raw.channels["n"], np.arange(1.0, 302.0))


def test_no_increasing_vector_carries_the_mapped_channels(tmp_path):
    path = tmp_path / "r.mat"
    scipy.io.savemat(path, {"k": np.arange(5.0), **SIG})
    with pytest.raises(RecordingError, match="r.mat: no variable is named like a time; the "
                       "increasing vectors and matrix rows: k \\(5 samples\\), but none has the "
                       "mapped channels 'P', 'gate' on it; give the recording's time_channel; "
                       "variables: k \\(5\\), P \\(301\\), gate \\(301\\)"):
        read_recording(path, channels=["P", "gate"])


def test_a_named_time_of_another_length_than_the_mapped_channel(tmp_path):
    path = tmp_path / "r.mat"
    scipy.io.savemat(path, {"t": np.r_[0.0, 1.2571], "x": np.r_[1.0, 2.0], **SIG})
    with pytest.raises(RecordingError, match="r.mat: channel 'P' is not on the time 't' \\(2 "
                       "samples\\): 'P' is 301; give the recording's time_channel"):
        read_recording(path, channels=["P"])
    with pytest.raises(RecordingError, match="several time vectors \\(t, time\\): t \\(2 samples\\), "
                       "time \\(301 samples\\), but none has the mapped channel 'Q'"):
        scipy.io.savemat(path, {"t": np.r_[0.0, 1.0], "time": TAU, **SIG})
        read_recording(path, channels=["Q"])
    raw = read_recording(path, channels=["P"])  # of the two names, one fits
    assert_array_equal(raw.time_s, TAU)
    assert "by its name, the only one that fits the mapped channels" in raw.notes[0]


def test_a_square_matrix_whose_row_and_column_both_increase(tmp_path):
    path = tmp_path / "r.mat"
    scipy.io.savemat(path, {"m": np.array([[0.0, 1.0, 2.0], [1.0, 5.0, 0.0], [2.0, 3.0, 9.0]])})
    with pytest.raises(RecordingError, match="m\\[1\\] \\(row\\) \\(3 samples\\), m\\[1\\] "
                       "\\(column\\) \\(3 samples\\), and each has a signal"):
        read_recording(path)
    with pytest.raises(RecordingError, match="m\\[1\\] is not one time axis: both row and column 1 "
                       "of the square matrix 'm' increase"):
        read_recording(path, time_channel="m[1]")


# ----------------------------------------------------------------- odd and hostile files


def _v73(path):
    f = h5py.File(path, "w", userblock_size=512)
    return f


def _attr(ds, cls):
    ds.attrs["MATLAB_class"] = np.bytes_(cls)
    return ds


def test_v73_odd_layouts_are_listed_and_ignored(tmp_path):
    path = tmp_path / "odd.mat"
    with _v73(path) as f:
        _attr(f.create_dataset("time", data=T[None, :]), "double")
        _attr(f.create_dataset("P", data=CH["P"][None, :]), "double")
        _attr(f.create_dataset("G", data=(10 * CH["gate"]).astype(np.int16)[None, :]), "int16")
        s = _attr(f.create_dataset("name", data=np.arange(6, dtype=np.uint32)[None, :]), "string")
        s.attrs["MATLAB_object_decode"] = 3
        cplx = np.zeros((1, T.size), dtype=[("real", "<f8"), ("imag", "<f8")])
        _attr(f.create_dataset("Z", data=cplx), "double")
        refs = f.create_group("#refs#")
        a = _attr(refs.create_dataset("a", data=T[None, :]), "double")
        cell = f.create_dataset("C", (1, 2), dtype=h5py.ref_dtype)
        cell[0, 0] = a.ref
        cell[0, 1] = a.ref
        _attr(cell, "cell")
        sp = f.create_group("S")
        sp.attrs["MATLAB_class"] = np.bytes_("double")
        sp.attrs["MATLAB_sparse"] = 3
        sp.create_dataset("data", data=np.ones(2))
        broken = f.create_dataset("B", (1, 1), dtype=h5py.ref_dtype)  # a null reference
        _attr(broken, "cell")
    raw = read_recording(path, channels=["P", "G"])
    assert_array_equal(raw.channels["P"], CH["P"])
    assert_array_equal(raw.channels["G"], (10 * CH["gate"]).astype(np.int16))
    assert set(raw.channels) == {"P", "G"}
    assert "(ignored: B, C, S, Z, name)" in raw.notes[0]  # h5py lists them by name
    with pytest.raises(RecordingError, match="variables: B \\(unreadable: ValueError: .*\\), C "
                       "\\(cell of 2\\), G \\(500\\), P \\(500\\), S \\(struct\\), Z "
                       "\\(unreadable: HDF5 type .*\\), name \\(unreadable: MATLAB class string\\)"):
        read_recording(path, time_channel="clock")


def test_declared_sizes_beyond_the_file_are_refused_before_loading(tmp_path, monkeypatch):
    path = tmp_path / "bomb.mat"
    with _v73(path) as f:  # 3.2 GB of fill values declared, no chunk written
        _attr(f.create_dataset("x", shape=(20000, 20000), dtype="f8", chunks=(100, 100),
                               compression="gzip"), "double")
        _attr(f.create_dataset("t", data=T[None, :]), "double")
    assert path.stat().st_size < 20000
    start = time.perf_counter()
    with pytest.raises(RecordingError, match="bomb.mat: variable 'x' declares 20000x20000 values "
                       "\\(3052 MB\\) in a file of .* kB: more than it can hold"):
        read_recording(path)
    assert time.perf_counter() - start < 1.0
    # v5: a compressed variable of 2000 x 2000 zeros (31 MB) in 31 kB, against a limit of
    # 200 times the file's size and at least 1 MB (256 MB in use: it would take longer)
    import campaign.bench.mat as reader

    monkeypatch.setattr(reader, "MIN_LIMIT_BYTES", 2**20)
    path = tmp_path / "bomb5.mat"
    n = 2000
    payload = (struct.pack("<II", 6, 8) + struct.pack("<II", 6, 0)
               + struct.pack("<II", 5, 8) + struct.pack("<ii", n, n)
               + struct.pack("<II", 1, 1) + b"x" + b"\0" * 7
               + struct.pack("<II", 9, 8 * n * n))
    z = zlib.compressobj(9)
    body = z.compress(struct.pack("<II", 14, len(payload) + 8 * n * n) + payload)
    block = bytes(1 << 22)
    for _ in range(8 * n * n // len(block)):
        body += z.compress(block)
    body += z.compress(bytes(8 * n * n % len(block))) + z.flush()
    header = b"MATLAB 5.0 MAT-file".ljust(116) + b"\0" * 8 + struct.pack("<H", 0x0100) + b"IM"
    path.write_bytes(header + struct.pack("<II", 15, len(body)) + body)
    assert scipy.io.whosmat(path) == [("x", (n, n), "double")]
    with pytest.raises(RecordingError, match="bomb5.mat: variable 'x' declares 2000x2000 values "
                       "\\(31 MB\\) in a file of 3. kB: more than it can hold"):
        read_recording(path)


def test_nan_in_a_mat_time_and_time_going_back(tmp_path):
    path = tmp_path / "r.mat"
    t = T.copy()
    t[100] = np.nan
    scipy.io.savemat(path, {"time": t, "P": CH["P"]})
    with pytest.raises(RecordingError, match="r.mat: time 'time' is not a number at sample 101 "
                       "\\(after t = 0.99 s\\)"):
        read_recording(path)
    t[100] = 0.5
    scipy.io.savemat(path, {"time": t, "P": CH["P"]})
    with pytest.raises(RecordingError, match="time 'time' is not monotonic: it goes back at "
                       "sample 101"):
        read_recording(path)


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the crash guard needs os.fork")
@pytest.mark.parametrize("offset, value", [(145, 0x08), (176, 0x00), (144, 5)])
def test_a_corrupt_file_that_crashes_scipys_reader_is_one_error(tmp_path, offset, value):
    """One byte of the first variable: the complex flag without an imaginary part, the type of
    its data tag, its class (sparse): scipy's v5 reader ends the process on each."""
    path = write_mat(tmp_path / "r.mat", T, CH)
    data = bytearray(path.read_bytes())
    assert data[128] == 14 and data[144] == 6 and data[176] == 9  # miMATRIX, double, miDOUBLE
    data[offset] = value
    path.write_bytes(bytes(data))
    with pytest.raises(RecordingError, match="r.mat: the MAT-file is corrupt: scipy's reader "
                       "crashes on it \\(SIG(SEGV|BUS)\\)"):
        read_recording(path)
