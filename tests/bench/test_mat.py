"""MAT recordings: v5 and v7.3, vectors, matrix with a time row, Simulink structures."""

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
