"""The writers: standard-conformant files, and their refusals."""

import datetime as dt

import comtrade
import numpy as np
import pytest
from numpy.testing import assert_allclose

from campaign.bench import write_comtrade, write_csv, write_mat
from campaign.bench.write import _rate_segments

T = np.arange(0, 1, 0.01)
CH = {"freq": 0.005 * (T >= 0.5), "P": 75 + 2 * np.sin(T)}


def test_cfg_lines_1999(tmp_path):
    cfg, dat = write_comtrade(tmp_path / "r.cfg", T, CH, {"P": "MW"}, "Plant A", 1999, "ASCII",
                              trigger_time_s=0.5, start_timestamp=dt.datetime(2027, 3, 8, 9, 30))
    lines = cfg.read_bytes().decode().split("\r\n")
    assert lines[0] == "Plant A,bench,1999"
    assert lines[1] == "2,2A,0D"
    assert len(lines[2].split(",")) == 13 and lines[2].endswith(",-99998,99998,1,1,P")
    assert lines[3].split(",")[4] == "MW"
    assert lines[4:7] == ["60", "1", "100,100"]
    assert lines[7:11] == ["08/03/2027,09:30:00.000000", "08/03/2027,09:30:00.500000", "ASCII", "1"]
    first = dat.read_text().splitlines()[0].split(",")
    assert first[:2] == ["1", "0"] and all(f.lstrip("-").isdigit() for f in first)
    rec = comtrade.load(str(cfg))
    assert rec.trigger_time == pytest.approx(0.5)
    assert rec.analog_channel_ids == ["freq", "P"]


def test_cfg_lines_2013_binary(tmp_path):
    cfg, dat = write_comtrade(tmp_path / "r.cfg", T, CH, None, rev_year=2013, data_format="BINARY")
    lines = cfg.read_bytes().decode().split("\r\n")
    assert lines[0].endswith(",2013") and lines[-3:] == ["0,0", "0,0", ""]
    assert ",-32767,32767," in lines[2]
    assert dat.stat().st_size == T.size * (4 + 4 + 2 * 2)
    rec = comtrade.Comtrade(use_numpy_arrays=True)
    rec.load(str(cfg))
    assert_allclose(rec.analog[1], CH["P"], atol=2 / 32767)


def test_missing_values(tmp_path):
    x = CH["P"].copy()
    x[3] = np.nan
    cfg, _ = write_comtrade(tmp_path / "r.cfg", T, {"P": x}, data_format="BINARY")
    rec = comtrade.Comtrade(use_numpy_arrays=True)
    rec.load(str(cfg))
    assert np.isnan(rec.analog[0][3]) and np.isfinite(rec.analog[0][4])


def test_rate_segments():
    t = np.r_[np.arange(0, 1, 0.1), 1 + np.arange(0, 5) * 0.01]
    assert _rate_segments(t) == [(pytest.approx(10.0), 11), (pytest.approx(100.0), 15)]
    assert _rate_segments(np.arange(4) * 0.5) == [(2.0, 4)]
    assert _rate_segments(np.cumsum(np.arange(1.0, 30.0))) is None


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"rev_year": 2005}, "rev_year must be 1999 or 2013"),
        ({"data_format": "FLOAT32"}, "FLOAT32 data need rev_year=2013"),
        ({"data_format": "HEX"}, "data_format must be"),
        ({"primary_secondary": "X"}, "primary_secondary must be 'P' or 'S'"),
        ({"station_name": "a,b"}, "cannot hold commas"),
    ],
)
def test_comtrade_refusals(tmp_path, kwargs, match):
    with pytest.raises(ValueError, match=match):
        write_comtrade(tmp_path / "r.cfg", T, CH, **kwargs)


def test_other_refusals(tmp_path):
    with pytest.raises(ValueError, match="must end in .cfg"):
        write_comtrade(tmp_path / "r.txt", T, CH)
    with pytest.raises(ValueError, match="channel 'P' has shape \\(3,\\)"):
        write_csv(tmp_path / "r.csv", T, {"P": [1, 2, 3]})
    with pytest.raises(ValueError, match="both ','"):
        write_csv(tmp_path / "r.csv", T, CH, delimiter=",", decimal=",")
    with pytest.raises(ValueError, match="'2P' is not a MATLAB variable name"):
        write_mat(tmp_path / "r.mat", T, {"2P": T})
    with pytest.raises(ValueError, match="layout must be"):
        write_mat(tmp_path / "r.mat", T, CH, layout="table")
