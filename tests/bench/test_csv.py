"""CSV/TSV recordings: delimiters, decimal commas, unit rows, and every bad file."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from campaign.bench import read_recording, write_csv
from campaign.errors import RecordingError

T = np.arange(0, 5, 0.01)
CH = {"freq": 0.005 * (T >= 2), "P": 75 + 2 * np.sin(T), "gate": 300 + 10 * np.cos(T)}


def test_semicolon_decimal_comma_and_unit_row(tmp_path):
    path = write_csv(tmp_path / "r.csv", T, CH, {"freq": "pu", "P": "MW", "gate": "mm"})
    text = path.read_text()
    assert text.splitlines()[1] == "s;pu;MW;mm"
    assert "0,005" in text  # the methodology's decimal comma
    raw = read_recording(path)
    assert raw.format == "csv"
    assert list(raw.channels) == ["freq", "P", "gate"]
    assert raw.units == {"freq": "pu", "P": "MW", "gate": "mm"}
    assert raw.trigger_time_s is None
    assert_allclose(raw.time_s, T, rtol=1e-11, atol=1e-12)
    for k, v in CH.items():
        assert_allclose(raw.channels[k], v, rtol=1e-11, atol=1e-12)


def test_tsv_without_units(tmp_path):
    path = write_csv(tmp_path / "r.tsv", T, CH, delimiter="\t", decimal=".")
    raw = read_recording(path)
    assert raw.units == {"freq": None, "P": None, "gate": None}
    assert_allclose(raw.channels["P"], CH["P"], rtol=1e-11)
    assert "tab delimiter" in raw.notes[0]


def test_whitespace_comments_bracket_units_and_ms(tmp_path):
    path = tmp_path / "r.txt"
    path.write_text(
        "# bench export\n"
        "% second comment\n"
        "Time  P[MW]  gate(mm)\n"
        "ms    MW     mm\n"
        "   \n"
        "0     75,0   300\n"
        "10    75,5   301\n"
        "20    76,0   302\n"
    )
    raw = read_recording(path)
    assert_allclose(raw.time_s, [0.0, 0.01, 0.02])
    assert_allclose(raw.channels["P[MW]"], [75.0, 75.5, 76.0])
    assert raw.units == {"P[MW]": "MW", "gate(mm)": "mm"}


def test_bracket_units_in_header_and_named_time_channel(tmp_path):
    path = tmp_path / "r.csv"
    path.write_text("n,clock,P [MW],gate (%)\n1,0.5,75,40\n2,0.6,76,41\n3,0.7,77,42\n")
    raw = read_recording(path, time_channel="clock")
    assert_allclose(raw.time_s, [0.5, 0.6, 0.7])
    assert raw.units == {"n": None, "P [MW]": "MW", "gate (%)": "%"}
    assert_array_equal(raw.channels["n"], [1, 2, 3])


def test_empty_cells_are_nan(tmp_path):
    path = tmp_path / "r.csv"
    path.write_text("t;a;b\n0;1;2\n0,1;;3\n0,2;1;4\n")
    raw = read_recording(path)
    assert np.isnan(raw.channels["a"][1])


@pytest.mark.parametrize(
    "content, match",
    [
        (b"", "the file is empty"),
        (b"# only a comment\n\n", "no data"),
        (b"time_s;P\n", "header but no data rows"),
        (b"time_s;P\ns;MW\n", "header but no data rows"),
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(200), "not a text.*PNG image"),
        (bytes(range(256)) * 4, "not a text.*binary data"),
        (b"0;1\n0,01;2\n", "no header row of channel names \\(line 1 holds numbers\\)"),
        (b"time\n0\n1\n", "single column"),
        (b"time;P\n0;1\n0,1;x\n", "non-numeric value 'x' at line 3, column 'P'"),
        (b"time;P\n0;1\n0,1;2;3\n", "line 3 has 3 fields, the header has 2"),
        (b"clock;P\n0;1\n1;2\n", "no time column.*columns: clock, P"),
        (b"t;P\n0;1\n0,02;2\n0,01;3\n", "not monotonic: it goes back at sample 3 \\(t = 0.01 s after 0.02 s\\)"),
        (b"t;P\n0;1\n0,01;2\n0,01;3\n", "duplicated: sample 3 repeats t = 0.01 s"),
        (b"t;P\n0;1\n0,01;2\n0,02;3\n0,5;4\n0,51;5\n", "gap of 0.48 s after t = 0.02 s \\(sample 3"),
        (b"t;P\n0;1\n;2\n0,02;3\n", "time column 't' is not a number at sample 2"),
        (b"t;P\nh;MW\n0;1\n1;2\n", "time column 't' has the unit 'h'"),
    ],
)
def test_bad_csv(tmp_path, content, match):
    path = tmp_path / "bad.csv"
    path.write_bytes(content)
    with pytest.raises(RecordingError, match=match) as err:
        read_recording(path)
    assert str(path) in str(err.value) and "\n" not in str(err.value)


def test_missing_file_and_time_channel(tmp_path):
    with pytest.raises(RecordingError, match="recording file not found"):
        read_recording(tmp_path / "nothing.csv")
    path = write_csv(tmp_path / "r.csv", T, CH)
    with pytest.raises(RecordingError, match="time column 'clock' not found; columns: time_s, freq"):
        read_recording(path, time_channel="clock")


def test_format_from_extension_or_plan(tmp_path):
    path = write_csv(tmp_path / "r.log", T, CH)
    with pytest.raises(RecordingError, match="cannot tell the format from the extension '.log'"):
        read_recording(path)
    assert read_recording(path, format="csv").format == "csv"
    with pytest.raises(RecordingError, match="unknown recording format 'xls'"):
        read_recording(path, format="xls")


def test_decimal_commas_late_in_the_file(tmp_path):
    rows = [f"{k};{k % 3}" for k in range(60)] + ["60;0,5", "61;1,25"]
    path = tmp_path / "r.csv"
    path.write_text("t;x\n" + "\n".join(rows) + "\n")
    raw = read_recording(path)
    assert_allclose(raw.channels["x"][-2:], [0.5, 1.25])


def test_comma_delimiter_decimal_point(tmp_path):
    path = write_csv(tmp_path / "r.csv", T, CH, {"P": "MW"}, delimiter=",", decimal=".")
    raw = read_recording(path)
    assert raw.units == {"freq": None, "P": "MW", "gate": None}
    assert_allclose(raw.channels["gate"], CH["gate"], rtol=1e-11)


# ----------------------------------------------------------------- encodings, names, time

TEXT = "время_с;Частота;Мощность\nс;Гц;МВт\n0,00;0,0;75,1\n0,01;0,0;75,2\n0,02;-0,3;75,3\n"


def test_a_utf8_bom_and_decimal_commas(tmp_path):
    path = tmp_path / "r.csv"
    path.write_bytes(b"\xef\xbb\xbf" + b"time;P [MW]\n0,0;1,5\n0,1;2,5\n")
    raw = read_recording(path, channels=["P [MW]"])
    assert list(raw.channels) == ["P [MW]"] and raw.units == {"P [MW]": "MW"}
    assert_allclose(raw.channels["P [MW]"], [1.5, 2.5])


def test_utf16_with_a_bom_as_spreadsheets_write_unicode_text(tmp_path):
    path = tmp_path / "r.txt"
    path.write_bytes(TEXT.replace("время_с", "t").replace(";", "\t").encode("utf-16"))
    raw = read_recording(path)
    assert raw.encoding == "utf-16" and "text read as utf-16 (byte order mark)" in raw.notes
    assert raw.units == {"Частота": "Гц", "Мощность": "МВт"}
    assert_allclose(raw.channels["Частота"], [0, 0, -0.3])


def test_a_cp1251_header_by_the_mapped_names(tmp_path):
    path = tmp_path / "r.csv"
    path.write_bytes(TEXT.replace("время_с", "t").encode("cp1251"))
    raw = read_recording(path, channels=["Мощность"])
    assert raw.encoding == "cp1251" and raw.units["Мощность"] == "МВт"
    assert_allclose(raw.channels["Мощность"], [75.1, 75.2, 75.3])
    assert read_recording(path, encoding="windows-1251").units["Частота"] == "Гц"
    with pytest.raises(RecordingError, match="r.csv: line 1: byte 0xd7 is not valid utf-8 \\(the "
                       "recording's encoding\\)"):
        read_recording(path, encoding="utf-8")


def test_the_encoding_found_in_the_header_decodes_the_rest(tmp_path):
    path = tmp_path / "r.csv"
    rows = "".join(f"{k / 100:.2f};{k % 7};75\n".replace(".", ",") for k in range(20000))
    path.write_bytes(("t;Частота;Мощность\n" + rows + "# конец\n").encode("cp1251"))
    raw = read_recording(path, channels=["Частота"])
    assert raw.encoding == "cp1251" and raw.time_s.size == 20000
    path.write_bytes(("t;Частота;Мощность\n" + rows).encode("cp1251") + b"\x98\n")
    with pytest.raises(RecordingError, match="line 20002: byte 0x98 is not valid cp1251 \\(the "
                       "encoding of the file's first"):
        read_recording(path, channels=["Частота"])


def test_duplicate_columns_matter_only_when_mapped(tmp_path):
    path = tmp_path / "r.csv"
    path.write_text("t;P;Q;P\n0;1;2;3\n1;2;3;4\n")
    raw = read_recording(path, channels=["Q"])
    assert list(raw.channels) == ["Q"]
    assert "left out, not mapped: 'P' (columns 2, 4: one name)" in raw.notes
    with pytest.raises(RecordingError, match="r.csv: channel 'P' is ambiguous: columns 2 and 4 "
                       "are both named 'P'"):
        read_recording(path, channels=["P"])


def test_several_time_columns_are_ambiguous(tmp_path):
    path = tmp_path / "r.csv"
    path.write_text("time;t [ms];P\n0;0;1\n1;1000;2\n")
    with pytest.raises(RecordingError, match="r.csv: several columns are named like a time "
                       "\\('time', 't \\[ms\\]'\\): give the recording's time_channel"):
        read_recording(path)
    raw = read_recording(path, time_channel="t [ms]")
    assert_allclose(raw.time_s, [0, 1]) and list(raw.channels) == ["time", "P"]
