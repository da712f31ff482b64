"""COMTRADE recordings: revisions, data formats, scaling, primary/secondary, rates, trigger."""

import re
import time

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


# ----------------------------------------------------------------- what real recorders write


def _package(cfg, encoding="utf-8", **edit):
    rec = comtrade.Comtrade(ignore_warnings=True, use_numpy_arrays=True, use_double_precision=True)
    rec.load(str(cfg), encoding=encoding)
    return rec


def _same_as_package(raw, ref):
    assert_allclose(raw.time_s, np.asarray(ref.time), rtol=0, atol=0)
    for ch, v in zip(ref.cfg.analog_channels, ref.analog, strict=True):
        assert_allclose(raw.channels[ch.name], np.asarray(v), rtol=0, atol=0)


@pytest.mark.parametrize("rev", ["1997", "2000", "0", ""])
def test_a_revision_year_no_standard_has_reads_with_the_1999_layout(tmp_path, rev):
    cfg, _, lines = _good_cfg(tmp_path, data_format="BINARY")
    lines[0] = f"Relay,R1,{rev}"
    cfg.write_text("\r\n".join(lines), newline="")
    raw = read_recording(cfg)
    _same_as_package(raw, _package(cfg))  # the package reads it too (warning of the year)
    assert f"revision year {rev or '(empty)'!r} is none of 1991, 1999, 2001, 2013: read with " \
           f"the 1999 layout" in raw.notes[1]
    assert raw.notes[0].startswith(f"COMTRADE {rev} BINARY")


def test_the_1999_layout_of_an_odd_year_includes_its_time_multiplier(tmp_path):
    # irregular times: the time stamps x the multiplier give the time (nrates = 0)
    t = np.cumsum(np.r_[0, 0.01 + 0.002 * np.sin(np.arange(39))])
    cfg, _ = write_comtrade(tmp_path / "i.cfg", t, {"x": t}, None, data_format="BINARY")
    lines = cfg.read_text().splitlines()
    assert lines[:1] == ["campaign,bench,1999"] and lines[-1] == "1"
    lines[-1] = "2"  # the stamps count 2 us each
    cfg.write_text("\r\n".join([lines[0].replace("1999", "1997"), *lines[1:]]), newline="")
    raw = read_recording(cfg)
    assert_allclose(raw.time_s, 2 * t, atol=2e-6)
    assert "1999 layout" in raw.notes[1]


def test_a_cp1251_cfg_with_cyrillic_names_and_units(tmp_path):
    names = {"Частота": "Гц", "Мощность": "МВт", "Ход": "мм"}
    chans = dict(zip(names, CH.values(), strict=True))
    cfg, _ = write_comtrade(tmp_path / "ru.cfg", T, chans, names, "Подстанция", rev_year=1999,
                            data_format="BINARY", encoding="cp1251")
    raw = read_recording(cfg, channels=["Частота", "Ход"])
    assert raw.encoding == "cp1251"
    assert raw.units == names
    _same_as_package(raw, _package(cfg, "cp1251"))
    assert "read as cp1251, under which the mapped channels 'Частота', 'Ход' are found" in raw.notes[1]
    # what the reader did before: Latin-1, and names the plan cannot find
    assert "Частота" not in [c.name for c in _package(cfg, "latin-1").cfg.analog_channels]
    # the plan's encoding wins, and a wrong one does not pass unnoticed
    assert read_recording(cfg, encoding="cp1251").units == names
    assert "Частота" not in read_recording(cfg, encoding="cp1252").channels


def test_a_gbk_cfg_with_chinese_names(tmp_path):
    chans = {"频率": CH["freq"], "有功功率": CH["P"], "导叶开度": CH["gate"]}
    cfg, _ = write_comtrade(tmp_path / "zh.cfg", T, chans, {"有功功率": "MW"}, "水电站",
                            rev_year=2013, data_format="BINARY32", encoding="gbk")
    raw = read_recording(cfg, channels=["有功功率"])
    assert raw.encoding == "gbk" and list(raw.channels) == list(chans)
    _same_as_package(raw, _package(cfg, "gbk"))


def test_ascii_names_with_a_non_utf8_unit_are_ambiguous_unless_the_plan_says(tmp_path):
    cfg, _ = write_comtrade(tmp_path / "u.cfg", T, {"P": CH["P"], "F": CH["freq"]},
                            {"P": "МВт"}, encoding="cp1251")
    with pytest.raises(RecordingError, match="u.cfg: cannot tell the text encoding: the mapped "
                       "channel 'P' is found under cp1251, cp1252.* but read differently "
                       "\\(channel 'P': analog channel 1 in 'МВт' under cp1251, analog channel 1 "
                       "in '.*' under cp1252\\); give the recording's encoding"):
        read_recording(cfg, channels=["P"])
    assert read_recording(cfg, channels=["P"], encoding="cp1251").units["P"] == "МВт"
    # F's unit is empty: every encoding reads F alike, the first that fits is taken
    raw = read_recording(cfg, channels=["F"])
    assert raw.encoding == "cp1251" and "and alike under cp1252" in raw.notes[1]


def test_a_plan_encoding_that_does_not_decode_is_an_error(tmp_path):
    cfg, _ = write_comtrade(tmp_path / "zh.cfg", T, {"频率": CH["freq"]}, encoding="gbk")
    with pytest.raises(RecordingError, match="zh.cfg: line 3: byte 0x.. is not valid utf-8 \\(the "
                       "recording's encoding\\)"):
        read_recording(cfg, encoding="utf-8")
    with pytest.raises(RecordingError, match="zh.cfg: unknown text encoding 'klingon'"):
        read_recording(cfg, encoding="klingon")


@pytest.mark.parametrize("padding", [["100,1000", "100,1000"], ["0,1000"]])
def test_a_sample_rate_list_padded_with_the_last_sample_number(tmp_path, padding):
    cfg, _, lines = _good_cfg(tmp_path)
    assert lines[6:8] == ["1", "100,1000"]
    lines[6:8] = [str(1 + len(padding)), "100,1000", *padding]
    cfg.write_text("\r\n".join(lines), newline="")
    raw = read_recording(cfg)
    _same_as_package(raw, _package(cfg))
    assert_allclose(raw.time_s, T, atol=1e-12)
    n = len(padding)
    assert (f"sample rate{'s' if n > 1 else ''} {', '.join(str(k + 2) for k in range(n))} of "
            f"{n + 1} repeat the last sample number 1000 (an empty segment, ignored)") in raw.notes


def test_blank_lines_and_a_trailing_comma_in_an_ascii_dat(tmp_path):
    cfg, dat, _ = _good_cfg(tmp_path)
    clean = _package(cfg)
    rows = dat.read_text().splitlines()
    dat.write_text("\r\n".join([*rows[:10], "", *rows[10:500], "  ", "", *rows[500:], "", ""])
                   + "\r\n", newline="")
    with pytest.raises(ValueError, match="invalid literal for int\\(\\) with base 10: ''"):
        _package(cfg)  # the package stops at the first blank line
    raw = read_recording(cfg)
    _same_as_package(raw, clean)
    assert "3 blank lines between the data lines skipped" in raw.notes
    dat.write_text("\r\n".join(r + "," for r in rows) + "\r\n", newline="")
    raw = read_recording(cfg)
    _same_as_package(raw, clean)
    assert "a trailing comma on 1000 data line(s) ignored" in raw.notes


def test_bad_ascii_values_are_named_by_sample_and_channel(tmp_path):
    cfg, dat, _ = _good_cfg(tmp_path)
    rows = dat.read_text().splitlines()
    rows[41] = ",".join(rows[41].split(",")[:3] + ["1e", rows[41].split(",")[4]])
    dat.write_text("\r\n".join(rows), newline="")
    with pytest.raises(RecordingError, match="r.dat: data sample 42, field 4 \\(channel 'P'\\): "
                       "'1e' is not a number"):
        read_recording(cfg)
    rows[41] = "42,410,1,2"
    dat.write_text("\r\n".join(rows), newline="")
    with pytest.raises(RecordingError, match="r.dat: data line 42 has 4 fields; the cfg's 3 "
                       "analog and 0 status channels need 5"):
        read_recording(cfg)


def test_a_trigger_before_the_start_is_kept_with_a_note(tmp_path):
    cfg, _ = write_comtrade(tmp_path / "r.cfg", T, CH, UNITS, trigger_time_s=-0.25)
    raw = read_recording(cfg)
    assert raw.trigger_time_s == pytest.approx(-0.25, abs=1e-9)
    assert "the trigger time stamp is 0.25 s before the start time stamp (the first sample)" \
           in raw.notes


def test_time_stamps_without_a_fraction_or_with_an_impossible_date(tmp_path):
    cfg, _, lines = _good_cfg(tmp_path, trigger_time_s=2.0)
    assert lines[8:10] == ["01/01/2000,00:00:00.000000", "01/01/2000,00:00:02.000000"]
    lines[8:10] = ["01/01/2000,00:00:00", "01/01/2000,00:00:02"]
    cfg.write_text("\r\n".join(lines), newline="")
    with pytest.raises(TypeError):
        _package(cfg)  # the package needs a fraction of a second
    assert read_recording(cfg).trigger_time_s == pytest.approx(2.0)
    lines[8:10] = ["1/1/2000,0:0:0", "1/1/2000,0:0:1.5"]  # the package wants 2-digit minutes
    cfg.write_text("\r\n".join(lines), newline="")
    with pytest.raises(TypeError):
        _package(cfg)
    assert read_recording(cfg).trigger_time_s == pytest.approx(1.5)
    lines[8] = "31/02/2000,00:00:00.0"
    cfg.write_text("\r\n".join(lines), newline="")
    raw = read_recording(cfg)
    assert raw.trigger_time_s is None
    assert any(n.startswith("line 9: the start time stamp '31/02/2000,00:00:00.0' is not a date "
                            "and time as dd/mm/yyyy") and n.endswith("no trigger from the cfg")
               for n in raw.notes)
    lines[8:10] = ["2000-01-01 00:00:00", "01/01/2000,00:00:02.0"]
    cfg.write_text("\r\n".join(lines), newline="")
    raw = read_recording(cfg)
    assert raw.trigger_time_s is None
    assert "is not 'dd/mm/yyyy,hh:mm:ss.ssssss'" in " ".join(raw.notes)
    _same_as_package(raw, _package(cfg))


def test_huge_declared_sizes_are_refused_before_anything_is_allocated(tmp_path):
    cfg, dat, lines = _good_cfg(tmp_path, data_format="BINARY")
    for edit, match in [
        (lambda ls: [*ls[:7], "100,4000000000000", *ls[8:]],
         "r.dat: the data file has 1000 samples, the cfg says 4000000000000"),
        (lambda ls: [ls[0], "2000000003,2000000000A,3D", *ls[2:]],
         "line 6: analog channel 4 of 2000000000 has 1 fields"),
        (lambda ls: [ls[0], "2000000000,2000000000A,0D", *ls[2:5], *[ls[2]] * 7],
         "the file ends at line 12, before analog channel 11 of 2000000000"),
        (lambda ls: [*ls[:6], "900000000", *ls[7:]], "line 9: expected 'samp,endsamp'"),
    ]:
        cfg.write_text("\r\n".join(edit(lines)), newline="")
        start = time.perf_counter()
        with pytest.raises(RecordingError, match=match):
            read_recording(cfg)
        assert time.perf_counter() - start < 1.0


def test_a_cfg_too_large_to_be_one(tmp_path, monkeypatch):
    import campaign.bench.comtrade as reader

    cfg, _, _ = _good_cfg(tmp_path)
    monkeypatch.setattr(reader, "MAX_CFG_BYTES", 100)
    with pytest.raises(RecordingError, match="r.cfg: 0 MB is not a COMTRADE configuration"):
        read_recording(cfg)


def test_a_binary_cfg_with_an_ascii_dat_and_a_longer_dat(tmp_path):
    cfg, dat, _ = _good_cfg(tmp_path, data_format="BINARY")
    write_comtrade(tmp_path / "a.cfg", T, CH, UNITS)
    (tmp_path / "a.dat").replace(dat)
    with pytest.raises(RecordingError, match="r.dat: the cfg says BINARY data but the data file "
                       "is text"):
        read_recording(cfg)
    cfg, dat, _ = _good_cfg(tmp_path, data_format="BINARY")
    dat.write_bytes(dat.read_bytes() * 2)
    raw = read_recording(cfg)
    assert raw.time_s.size == 1000
    assert "the data file holds 1000 sample(s) more than the cfg's 1000: not read" in raw.notes


def test_timestamps_that_go_back(tmp_path):
    t = np.cumsum(np.r_[0, 0.01 + 0.002 * np.sin(np.arange(39))])
    cfg, dat = write_comtrade(tmp_path / "i.cfg", t, {"x": t}, None, data_format="ASCII")
    rows = dat.read_text().splitlines()
    rows[20], rows[21] = rows[21], rows[20]
    dat.write_text("\r\n".join(rows), newline="")
    with pytest.raises(RecordingError, match="i.cfg: time is not monotonic: it goes back at "
                       "sample 22"):
        read_recording(cfg)


def test_a_2013_cfg_with_a_malformed_time_code_line(tmp_path):
    cfg, _, lines = _good_cfg(tmp_path, rev_year=2013)
    assert lines[-2:] == ["0,0", "0,0"]
    lines[-2:] = ["+1h", "0"]
    cfg.write_text("\r\n".join(lines), newline="")
    with pytest.raises(ValueError):
        _package(cfg)
    raw = read_recording(cfg)
    assert "line 13: '+1h' is not 'time_code,local_code' or 'tmq_code,leapsec': ignored" in raw.notes


def test_a_cff_whose_dat_section_says_another_format(tmp_path):
    cfg, dat = write_comtrade(tmp_path / "r.cfg", T, CH, UNITS, rev_year=2013, data_format="BINARY")
    cff = tmp_path / "r.cff"
    data = dat.read_bytes()
    cff.write_bytes(b"--- file type: CFG ---\r\n" + cfg.read_bytes()
                    + f"--- file type: DAT FLOAT32: {len(data)} ---\r\n".encode() + data)
    with pytest.raises(RecordingError, match="r.cff: the .cff's DAT section says FLOAT32, its CFG "
                       "section BINARY"):
        read_recording(cff)
    cff.write_bytes(b"--- file type: CFG ---\r\n" + cfg.read_bytes())
    with pytest.raises(RecordingError, match="r.cff: the .cff has no '--- file type: DAT"):
        read_recording(cff)
