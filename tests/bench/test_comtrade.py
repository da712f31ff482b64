"""COMTRADE recordings: revisions, data formats, scaling, primary/secondary, rates, trigger."""

import re

import comtrade
import numpy as np
import pytest
from numpy.testing import assert_allclose

from campaign.bench import read_recording, write_comtrade
from campaign.errors import RecordingError

T = np.arange(0, 10, 0.01)
CH = {"freq": -0.005 * (T >= 2), "P": 75 + 2 * np.sin(T), "gate": 300 + 10 * np.cos(T)}
UNITS = {"freq": "pu", "P": "MW", "gate": "mm"}


def _resolution(cfg_path):
    """Half of each channel's multiplier a: the format's resolution."""
    rec = comtrade.Comtrade(ignore_warnings=True)
    rec.load(str(cfg_path))
    return {ch.name: abs(ch.a) / 2 for ch in rec.cfg.analog_channels}


@pytest.mark.parametrize(
    "rev, fmt", [(1999, "ASCII"), (1999, "BINARY"), (2013, "ASCII"), (2013, "BINARY"),
                 (2013, "BINARY32")]
)
def test_round_trip_integer_formats(tmp_path, rev, fmt):
    cfg, dat = write_comtrade(tmp_path / "r.cfg", T, CH, UNITS, "Station", rev, fmt,
                              trigger_time_s=2.0)
    raw = read_recording(cfg)
    assert raw.format == "comtrade"
    assert raw.units == UNITS
    assert raw.trigger_time_s == pytest.approx(2.0, abs=1e-9)
    assert_allclose(raw.time_s, T, atol=1e-9)
    for name, half_a in _resolution(cfg).items():
        assert np.max(np.abs(raw.channels[name] - CH[name])) <= half_a * (1 + 1e-6)
    assert str(rev) in raw.notes[0] and fmt in raw.notes[0]


def test_float32(tmp_path):
    cfg, _ = write_comtrade(tmp_path / "r.cfg", T, CH, UNITS, "S", 2013, "FLOAT32")
    raw = read_recording(cfg)
    for name, v in CH.items():
        assert_allclose(raw.channels[name], v.astype(np.float32), rtol=0, atol=0)


def test_dat_path_reads_the_cfg_beside_it(tmp_path):
    cfg, dat = write_comtrade(tmp_path / "r.cfg", T, CH, UNITS)
    raw = read_recording(dat)
    assert raw.path == cfg
    assert_allclose(raw.channels["P"], CH["P"], atol=1e-4)


def test_secondary_values_become_primary(tmp_path):
    # 100 MW through a 1000:1 transducer ratio: the file holds 0.075 "secondary" units
    ratios = {"P": (1000.0, 1.0), "gate": (2.0, 1.0)}
    cfg, _ = write_comtrade(tmp_path / "s.cfg", T, CH, UNITS, rev_year=1999, data_format="BINARY",
                            primary_secondary="S", ratios=ratios)
    assert ",1000,1,S" in cfg.read_bytes().decode()
    package = comtrade.Comtrade(ignore_warnings=True, use_numpy_arrays=True)
    package.load(str(cfg))
    # the package applies a*x+b only: the values stay secondary
    assert_allclose(package.analog[1], CH["P"] / 1000.0, rtol=1e-4)
    raw = read_recording(cfg)
    assert_allclose(raw.channels["P"], CH["P"], atol=2 / 65534 * 1.001)
    assert_allclose(raw.channels["gate"], CH["gate"], atol=20 / 65534 * 1.001)
    assert "converted to primary: freq x 1/1, P x 1000/1, gate x 2/1" in raw.notes[-1]


def test_two_sample_rates_on_the_fastest(tmp_path):
    t = np.concatenate([np.arange(0, 5, 0.01), 5 + np.arange(0, 2000) * 0.001])
    x = 1 + 0.1 * t  # linear: interpolation is exact
    cfg, _ = write_comtrade(tmp_path / "m.cfg", t, {"x": x}, None, "S", 2013, "ASCII")
    assert "\r\n2\r\n100,501\r\n1000,2500\r\n" in cfg.read_bytes().decode()
    raw = read_recording(cfg)
    assert_allclose(np.diff(raw.time_s), 0.001, atol=1e-9)
    assert raw.time_s[-1] == pytest.approx(t[-1])
    assert_allclose(raw.channels["x"], 1 + 0.1 * raw.time_s, atol=1e-4)
    assert "2 sample rates (100 Hz, 1000 Hz) interpolated onto 1000 Hz" in raw.notes[-1]


def test_irregular_times_use_timestamps(tmp_path):
    t = np.cumsum(np.r_[0, 0.01 + 0.002 * np.sin(np.arange(39))])
    cfg, _ = write_comtrade(tmp_path / "i.cfg", t, {"x": t}, None, data_format="BINARY")
    assert "\r\n0\r\n0,40\r\n" in cfg.read_bytes().decode()
    raw = read_recording(cfg)
    assert_allclose(raw.time_s, t, atol=1e-6)


def test_no_trigger_is_the_first_sample(tmp_path):
    cfg, _ = write_comtrade(tmp_path / "r.cfg", T + 3.0, CH, UNITS)
    raw = read_recording(cfg)
    assert raw.time_s[0] == 0.0  # COMTRADE time starts at the first sample
    assert raw.trigger_time_s == 0.0


def _good_cfg(tmp_path, **kw):
    cfg, dat = write_comtrade(tmp_path / "r.cfg", T, CH, UNITS, **kw)
    return cfg, dat, cfg.read_text().splitlines()


@pytest.mark.parametrize(
    "edit, match",
    [
        (lambda ls: ls[:5], "corrupt COMTRADE header: the file ends at line 5, before the line "
         "frequency"),
        (lambda ls: [ls[0], "4,3A,0D", *ls[2:]], "line 2: 4 channels in all but 3 analog \\+ 0 "
         "status = 3"),
        (lambda ls: [ls[0], "4,4A,0D", *ls[2:]], "line 6: analog channel 4 of 4 has 1 fields"),
        (lambda ls: [ls[0], "3,2A,1D", *ls[2:]], "line 5: status channel 1 of 1: expected"),
        (lambda ls: [ls[0], "three channels", *ls[2:]], "line 2: expected the channel counts"),
        (lambda ls: [ls[0].replace("1999", "REL670"), *ls[1:]], "line 1: the revision year "
         "'REL670' is not a year"),
        (lambda ls: [ls[0] + ",x", *ls[1:]], "line 1: expected 'station_name,rec_dev_id,rev_year'"),
        (lambda ls: [*ls[:2], ls[2].replace(",pu,", ",pu,x,"), *ls[3:]], "line 3: analog channel 1: "
         "a number field"),
        (lambda ls: [x.replace("ASCII", "EBCDIC") for x in ls], "unknown data file type 'EBCDIC'"),
        (lambda ls: [*ls[:6], "2", "100,1000", "50,900", *ls[8:]], "line 9: last sample number 900 "
         "does not follow the previous"),
        (lambda ls: [*ls[:6], "2", "0,500", "0,1000", *ls[8:]], "line 8: sample rate 0 Hz must be "
         "positive"),
        (lambda ls: [*ls[:2], ls[2].replace(",0,-99998,", ",late,-99998,"), *ls[3:]],
         "line 3: analog channel 1: a number field"),
        (lambda ls: [*ls[:7], "100,zero", *ls[8:]], "line 8: expected 'samp,endsamp'"),
    ],
)
def test_corrupt_cfg(tmp_path, edit, match):
    cfg, _, lines = _good_cfg(tmp_path)
    cfg.write_text("\r\n".join(edit(lines)), newline="")
    with pytest.raises(RecordingError, match=match) as err:
        read_recording(cfg)
    assert str(cfg) in str(err.value)


def test_bad_data_files(tmp_path):
    cfg, dat, _ = _good_cfg(tmp_path, data_format="BINARY")
    good = dat.read_bytes()
    dat.write_bytes(good[: len(good) // 2])
    with pytest.raises(RecordingError, match="the data file has 500 samples, the cfg says 1000"):
        read_recording(cfg)
    dat.write_bytes(good[:-3])
    with pytest.raises(RecordingError, match="not a whole number of 14-byte BINARY samples"):
        read_recording(cfg)
    dat.write_bytes(b"")
    with pytest.raises(RecordingError, match="r.dat: the file is empty"):
        read_recording(cfg)
    dat.unlink()
    with pytest.raises(RecordingError, match="the COMTRADE data file r.dat is not beside it"):
        read_recording(cfg)

    cfg, dat, _ = _good_cfg(tmp_path, data_format="ASCII")
    rows = dat.read_text().splitlines()
    dat.write_text("\n".join(rows[:10]))
    with pytest.raises(RecordingError, match="the data file has 10 samples, the cfg says 1000"):
        read_recording(cfg)
    dat.write_text("\n".join(r + ",7" for r in rows))
    with pytest.raises(RecordingError, match="data line 1 has 6 fields; the cfg's 3 analog and 0 "
                       "status channels need 5"):
        read_recording(cfg)
    dat.write_bytes(bytes(range(256)) * 40)
    with pytest.raises(RecordingError, match="the cfg says ASCII data but the data file is binary"):
        read_recording(cfg)


def test_not_a_cfg(tmp_path):
    path = tmp_path / "x.cfg"
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(100))
    with pytest.raises(RecordingError, match="not a COMTRADE configuration \\(text\\) file: it "
                       "looks like a PNG image"):
        read_recording(path)
    path.write_bytes(b"")
    with pytest.raises(RecordingError, match="x.cfg: the file is empty"):
        read_recording(path)
    with pytest.raises(RecordingError, match="y.dat: recording file not found"):
        read_recording(tmp_path / "y.dat")
    (tmp_path / "y.dat").write_bytes(b"1,0,5\n")
    with pytest.raises(RecordingError, match="y.cfg: COMTRADE configuration file not found"):
        read_recording(tmp_path / "y.dat")


def test_duplicate_names_and_a_zero_multiplier_only_matter_when_mapped(tmp_path):
    cfg, _, lines = _good_cfg(tmp_path)
    lines[3] = lines[3].replace(",P,", ",freq,")  # analog channels 1 and 2 are both 'freq'
    lines[4] = re.sub(r"^(3,gate,,,mm,)[^,]+,", r"\g<1>0,", lines[4])  # gate: a = 0
    cfg.write_text("\r\n".join(lines), newline="")
    ref = comtrade.Comtrade(ignore_warnings=True, use_numpy_arrays=True)
    ref.load(str(cfg))  # the package reads it
    assert [ch.name for ch in ref.cfg.analog_channels] == ["freq", "freq", "gate"]
    raw = read_recording(cfg, channels=[])
    assert raw.channels == {}
    assert raw.notes[-1] == ("left out, not mapped: 'freq' (analog channels 1, 2: one name); "
                             "'gate' (analog channel 3: has the multiplier a = 0)")
    with pytest.raises(RecordingError, match="r.cfg: channel 'freq' is ambiguous: analog channels "
                       "1 and 2 are both named 'freq'; expected one channel of that name"):
        read_recording(cfg, channels=["freq"])
    with pytest.raises(RecordingError, match="r.cfg: channel 'gate' \\(analog channel 3\\) has "
                       "the multiplier a = 0: every sample reads as b = 300"):
        read_recording(cfg, channels=["gate"])


@pytest.mark.parametrize("fmt", ["ASCII", "BINARY"])
def test_cff_single_file(tmp_path, fmt):
    cfg, dat = write_comtrade(tmp_path / "r.cfg", T, CH, UNITS, rev_year=2013, data_format=fmt,
                              trigger_time_s=2.0)
    data = dat.read_bytes()
    section = "DAT ASCII" if fmt == "ASCII" else f"DAT BINARY: {len(data)}"
    cff = tmp_path / "r.cff"
    cff.write_bytes(b"--- file type: CFG ---\r\n" + cfg.read_bytes()
                    + f"--- file type: {section} ---\r\n".encode() + data)
    raw = read_recording(cff)
    assert raw.path == cff and raw.units == UNITS
    for name, half_a in _resolution(cfg).items():
        assert np.max(np.abs(raw.channels[name] - CH[name])) <= half_a * (1 + 1e-6)
    cff.write_bytes(b"--- file type: HDR ---\r\nnothing\r\n")
    with pytest.raises(RecordingError, match="not a COMTRADE .cff file: no '--- file type: CFG"):
        read_recording(cff)
