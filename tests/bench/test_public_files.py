"""Recordings written by other software and devices, read where they are kept: the COMTRADE
files in ``../shared/recordings/public/`` (its README gives their sources and licences; never
copied into this repository) and SciPy's own MAT test files as scipy installs them. A test
whose files are absent is skipped, saying why.

Every COMTRADE file that imports gives exactly what the ``comtrade`` package reads (secondary
values times their ratio, as the module documents); every MAT-file exactly what
scipy.io.loadmat reads; the rest is one RecordingError line naming the file.
"""

import shutil
import warnings
from pathlib import Path

import comtrade
import numpy as np
import pytest
import scipy.io
from numpy.testing import assert_array_equal

from campaign.bench import read_recording
from campaign.errors import RecordingError

FILES = Path(__file__).resolve().parents[3] / "shared" / "recordings" / "public"
SCIPY_MAT = Path(scipy.io.__file__).parent / "matlab" / "tests" / "data"

needs_public = pytest.mark.skipif(
    not FILES.is_dir(), reason=f"the public recordings are not on this machine ({FILES} is "
    "absent: they live in ../shared, never in this repository)")
needs_scipy_mat = pytest.mark.skipif(not SCIPY_MAT.is_dir(),
                                     reason="scipy installed without its test data")


def package(cfg, encoding="utf-8"):
    """The record as the comtrade package reads it (double precision, numpy arrays)."""
    rec = comtrade.Comtrade(ignore_warnings=True, use_numpy_arrays=True, use_double_precision=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rec.load(str(cfg), encoding=encoding)
    return rec


def primary(ch, values, time_s):
    """The package's values of a channel as this project documents them: secondary values
    times the ratio, a skewed channel interpolated back onto the record's time."""
    v = values * (ch.primary / ch.secondary) if ch.pors.strip().upper() == "S" else values
    return np.interp(time_s, time_s + ch.skew * 1e-6, v) if ch.skew else v


@pytest.mark.parametrize(
    "name, encoding, n, fmt",
    [
        ("sample_ascii.cfg", "utf-8", 40, "ASCII"),
        ("sample_bin.cfg", "utf-8", 5, "BINARY"),
        ("sample_iso8859-1.cfg", "latin-1", 40, "ASCII"),
        ("sample_iso8859-1_bin.cfg", "latin-1", 40, "BINARY"),
        ("sample_ascii.cff", "utf-8", 40, "ASCII"),
        ("sample_float32.cff", "utf-8", 301, "FLOAT32"),
        ("keating_1999.CFG", "utf-8", 2048, "ASCII"),
        ("gbk_1991.cfg", "gbk", 120, "ASCII"),
    ],
)
@needs_public
def test_public_comtrade_files_read_as_the_package_reads_them(name, encoding, n, fmt):
    path = FILES / name
    want = {"gbk_1991.cfg": ["Ua对侧"], "sample_iso8859-1.cfg": ["IA"]}.get(name)
    raw = read_recording(path, channels=want)
    ref = package(path, encoding)
    assert fmt in raw.notes[0] and raw.time_s.size == n == ref.total_samples
    assert_array_equal(raw.time_s, np.asarray(ref.time))
    assert list(raw.channels) == [ch.name for ch in ref.cfg.analog_channels]
    for ch, values in zip(ref.cfg.analog_channels, ref.analog, strict=True):
        assert_array_equal(raw.channels[ch.name], primary(ch, np.asarray(values), raw.time_s))
        assert raw.units[ch.name] == (ch.uu.strip() or None)
    assert raw.trigger_time_s == pytest.approx(ref.trigger_time, abs=1e-12)


@needs_public
def test_the_real_gbk_record_names_its_channels_in_chinese():
    raw = read_recording(FILES / "gbk_1991.cfg", channels=["Ua对侧", "Ia1"])
    assert raw.encoding == "gbk"
    assert "read as gbk, under which the mapped channels 'Ua对侧', 'Ia1' are found" in raw.notes[1]
    assert {"Ua对侧", "Ub对侧", "Ia对侧"} <= set(raw.channels)
    # the package reads it only when told the encoding; Latin-1 garbles the names
    with pytest.raises(UnicodeDecodeError):
        package(FILES / "gbk_1991.cfg")
    assert "Ua对侧" not in [ch.name for ch in package(FILES / "gbk_1991.cfg", "latin-1").cfg.analog_channels]
    # the plan may say it
    assert read_recording(FILES / "gbk_1991.cfg", encoding="GBK").channels.keys() == raw.channels.keys()


@needs_public
def test_the_real_meter_record_has_its_odd_rate_and_trigger():
    raw = read_recording(FILES / "keating_1999.DAT")  # the .CFG beside the upper-case .DAT
    assert raw.path.name == "keating_1999.CFG"
    assert_array_equal(np.diff(raw.time_s)[:3], np.diff(np.arange(4) / 30707.244140625))
    assert raw.trigger_time_s == pytest.approx(0.024956)  # 05:33:03.790289 - .765333
    assert raw.units["I1"] == "ampere"


@pytest.mark.parametrize("cfg, dat", [("sample_ascii.cfg", "sample_ascii_missing.dat"),
                                      ("sample_bin.cfg", "sample_bin_missing.dat")])
@needs_public
def test_missing_values_read_as_nan_like_the_package(tmp_path, cfg, dat):
    shutil.copy(FILES / cfg, tmp_path / "m.cfg")
    shutil.copy(FILES / dat, tmp_path / "m.dat")
    raw = read_recording(tmp_path / "m.cfg")
    ref = package(tmp_path / "m.cfg")
    nans = 0
    for ch, values in zip(ref.cfg.analog_channels, ref.analog, strict=True):
        assert_array_equal(raw.channels[ch.name], primary(ch, np.asarray(values), raw.time_s))
        nans += int(np.isnan(raw.channels[ch.name]).sum())
    assert nans > 0


MAT_READ = {  # file -> (time label, channel names)
    "testmatrix_4.2c_SOL2.mat": ("testmatrix[1]", ["testmatrix[2]", "testmatrix[3]"]),
    "testmatrix_7.4_GLNX86.mat": ("testmatrix[1]", ["testmatrix[2]", "testmatrix[3]"]),
    "testmulti_7.4_GLNX86.mat": ("a[1]", ["a[2]", "a[3]"]),
}
MAT_REFUSED = {
    "testhdf5_7.4_GLNX86.mat": "increasing vectors and matrix rows: testdouble \\(9 samples\\), "
                               "but none has a signal of its length",
    "teststruct_7.4_GLNX86.mat": "no time vector.*variables: teststruct \\(struct\\)",
    "testcell_7.4_GLNX86.mat": "no time vector.*variables: testcell \\(cell 4\\)",
    "testsparse_7.4_GLNX86.mat": "no time vector.*variables: testsparse \\(csc_matrix\\)",
    "testcomplex_7.4_GLNX86.mat": "no time vector.*variables: testcomplex \\(complex 9\\)",
    "teststring_7.4_GLNX86.mat": "no time vector.*variables: teststring \\(char\\)",
    "testobject_7.4_GLNX86.mat": "no time vector.*variables: testobject \\(struct\\)",
    "testfunc_7.4_GLNX86.mat": "no time vector.*variables: testfunc \\(MatlabFunction\\)",
    "big_endian.mat": "floats\\[1\\] \\(row\\) \\(2 samples\\), floats\\[1\\] \\(column\\) \\(2 "
                      "samples\\), and each has a signal of its length: cannot tell which",
    "debigged_m4.mat": "variable 'a' declares 134217728x3 values \\(3072 MB\\) in a file of 1 kB",
    "corrupted_zlib_data.mat": "not a MAT-file scipy can read",
    "malformed1.mat": "not a MAT-file scipy can read",
}


@pytest.mark.parametrize("name", MAT_READ)
@needs_scipy_mat
def test_matlab_written_mat_files_read_as_loadmat_reads_them(name):
    raw = read_recording(SCIPY_MAT / name)
    tlabel, names = MAT_READ[name]
    var = tlabel.split("[")[0]
    matrix = scipy.io.loadmat(SCIPY_MAT / name)[var]
    rows = matrix if matrix.shape[0] <= matrix.shape[1] else matrix.T
    assert f"time '{tlabel}'" in raw.notes[0] and "the only increasing vector" in raw.notes[0]
    assert_array_equal(raw.time_s, rows[0])
    assert list(raw.channels) == names
    for k, n in enumerate(names, start=1):
        assert_array_equal(raw.channels[n], rows[k])


@pytest.mark.parametrize("name", MAT_REFUSED)
@needs_scipy_mat
def test_matlab_written_mat_files_without_a_time_are_refused(name):
    path = SCIPY_MAT / name
    with pytest.raises(RecordingError, match=MAT_REFUSED[name]) as err:
        read_recording(path)
    assert str(err.value).startswith(f"{path}: ") and "\n" not in str(err.value)


@needs_scipy_mat
def test_every_mat_file_of_scipys_tests_reads_or_is_one_clean_error(monkeypatch):
    import campaign.bench.mat as reader

    # scipy reads its own test files without crashing: no need of the forked probe (30 ms each)
    monkeypatch.setattr(reader, "_probe", lambda path: None)
    files = sorted(SCIPY_MAT.glob("*.mat"))
    assert len(files) > 50
    read = 0
    for path in files:
        try:
            raw = read_recording(path)
        except RecordingError as err:
            assert str(err).startswith(f"{path}: ")
            assert "\n" not in str(err)
            continue
        read += 1
        assert raw.time_s.size >= 2 and raw.channels
    assert read >= 5
