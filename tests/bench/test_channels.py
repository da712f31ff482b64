"""load_bench_test: mapping, units to per unit, alignment, resampling, and the bad cases."""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from campaign.bench import load_bench_test, to_pu, write_comtrade, write_csv, write_mat
from campaign.bench.align import plan_grid
from campaign.errors import RecordingError
from campaign.plan.schema import Channel

STEP = -0.005  # test #1's frequency step [pu]


def _pu_signals(tau):
    """The signals of a synthetic open-loop test, tau seconds from the disturbance [pu]."""
    on = tau >= 0
    return {
        "freq_dev": STEP * on,
        "TU_pelec": 0.79 + 0.1 * (1 - np.exp(-np.clip(tau, 0, None) / 5.0)) * on,
        "gate": 0.7 + 0.05 * np.sin(0.3 * tau),
    }


def _synthetic_file(tmp_path, example_plan, t_file, t_dist, name="rec.csv", noise=0.0):
    u = example_plan.unit
    pu = _pu_signals(t_file - t_dist)
    rng = np.random.default_rng(1)
    channels = {
        "F": pu["freq_dev"] * u.rated_frequency_hz + noise * rng.standard_normal(t_file.size),
        "P": pu["TU_pelec"] * u.rated_turbine_power_mw,
        "G": u.stroke_mm(pu["gate"]),
    }
    return write_csv(tmp_path / name, t_file, channels, {"F": "Hz", "P": "MW", "G": "mm"})


MAPPING = {"freq_dev": ("F", "Hz"), "TU_pelec": ("P", "MW"), "gate": ("G", "mm")}


def test_offset_time_base_units_and_declared_disturbance(tmp_path, example_plan, with_recording):
    t_file = 1000.0 + np.arange(0, 45, 0.005)  # 200 Hz, an absolute time base
    t_dist = 1012.3437  # between two samples of the file
    _synthetic_file(tmp_path, example_plan, t_file, t_dist)
    test = with_recording(1, "rec.csv", MAPPING, {"disturbance_time_s": t_dist}, duration_s=30.0)
    trace = load_bench_test(example_plan, test, tmp_path)

    grid = np.arange(3001) / 100.0  # floor(30 s x 100 Hz) + 1 samples, as simulate returns
    assert_array_equal(trace.time_s, grid)
    assert_array_equal(trace.time_s, plan_grid(30.0, example_plan.simulation.sample_rate_hz))
    assert set(trace.signals) == {"freq_dev", "TU_pelec", "gate"}  # pid_out... not invented
    assert trace.start_s == 10.0 and trace.test_number == 1
    assert trace.disturbance_time_in_file_s == t_dist
    want = _pu_signals(grid - 10.0)
    away = np.abs(grid - 10.0) > 0.006  # the step is smeared over one file sample
    for name in ("freq_dev", "TU_pelec"):
        assert_allclose(trace[name][away], want[name][away], atol=1e-9)
    assert_allclose(trace["gate"], want["gate"], atol=1e-6)  # mm -> pu by the calibration
    # the step lands on the sample at start_s: alignment within one sample
    assert int(np.argmax(trace["freq_dev"] < STEP / 2)) == 1000
    assert len(trace.sha256) == 64 and trace.source == tmp_path / "rec.csv"
    assert any("declared" in n for n in trace.notes)
    assert list(trace.to_pandas().columns) == ["time_s", "freq_dev_pu", "TU_pelec_pu", "gate_pu"]


def test_auto_detected_noisy_step(tmp_path, example_plan, with_recording):
    t_file = 3.0 + np.arange(0, 40, 0.01)
    t_dist = 16.37
    # 0.3 Hz step in 6 mHz of noise (sigma)
    _synthetic_file(tmp_path, example_plan, t_file, t_dist, noise=0.006)
    test = with_recording(1, "rec.csv", MAPPING, duration_s=25.0)
    trace = load_bench_test(example_plan, test, tmp_path)
    assert abs(trace.disturbance_time_in_file_s - t_dist) <= 0.02 + 1e-9  # within 2 samples
    assert "found where freq_dev leaves its initial level" in trace.notes[-2]


def test_closed_loop_load_step_from_sim_pelec(tmp_path, example_plan, with_recording):
    t = np.arange(0, 30, 0.01)
    t_dist = 8.0
    p0 = 81.0
    rng = np.random.default_rng(3)
    load = p0 + 0.05 * 95 * (t >= t_dist) + 0.02 * rng.standard_normal(t.size)
    write_mat(tmp_path / "r.mat", t, {"Sim_pelec": load, "F": 0 * t}, layout="matrix")
    test = with_recording(4, "r.mat", {"Sim_pelec": ("opvar[2]", "MW")}, duration_s=20.0)
    trace = load_bench_test(example_plan, test, tmp_path)
    assert abs(trace.disturbance_time_in_file_s - t_dist) <= 0.02
    assert trace["Sim_pelec"][:450].mean() == pytest.approx(p0 / 95, abs=1e-3)
    assert trace["Sim_pelec"][600:].mean() == pytest.approx(p0 / 95 + 0.05, abs=1e-3)


def test_gate_ramp_from_the_gate(tmp_path, example_plan, with_recording):
    t = np.arange(0, 40, 0.01)
    t_dist = 12.0
    rng = np.random.default_rng(5)
    gate_pu = 0.6 + 0.01 * np.clip(t - t_dist, 0, 5) + 1e-4 * rng.standard_normal(t.size)
    write_csv(tmp_path / "g.csv", t, {"gate": 100 * gate_pu}, {"gate": "%"})
    test = with_recording(12, "g.csv", {"gate": ("gate", "%")}, duration_s=25.0)
    trace = load_bench_test(example_plan, test, tmp_path)
    assert abs(trace.disturbance_time_in_file_s - t_dist) <= 0.05
    assert trace["gate"][-1] == pytest.approx(0.65, abs=1e-3)


def test_comtrade_trigger_and_secondary_values(tmp_path, example_plan, with_recording):
    t = np.arange(0, 40, 0.001)  # 1 kHz
    t_trig = 7.5
    f_hz = 60 + 60 * STEP * (t >= t_trig)  # absolute frequency
    write_comtrade(tmp_path / "r.cfg", t, {"f": f_hz, "P": 75 + 0 * t}, {"f": "Hz", "P": "MW"},
                   data_format="BINARY", trigger_time_s=t_trig, primary_secondary="S",
                   ratios={"P": (100.0, 1.0)})
    test = with_recording(1, "r.cfg", {"freq_dev": ("f", "Hz"), "TU_pelec": ("P", "MW")},
                          start_s=5.0, duration_s=20.0)
    trace = load_bench_test(example_plan, test, tmp_path)
    assert trace.disturbance_time_in_file_s == pytest.approx(t_trig)
    assert any("COMTRADE trigger" in n for n in trace.notes)
    assert any("absolute frequency" in n for n in trace.notes)
    assert_allclose(trace["freq_dev"][:499], 0, atol=1e-5)
    assert_allclose(trace["freq_dev"][501:], STEP, atol=1e-5)
    assert_allclose(trace["TU_pelec"], 75 / 95, atol=1e-6)
    # the hash covers the cfg and the dat
    before = trace.sha256
    dat = tmp_path / "r.dat"
    data = bytearray(dat.read_bytes())
    data[-1] ^= 1
    dat.write_bytes(bytes(data))
    assert load_bench_test(example_plan, test, tmp_path).sha256 != before


def test_scaled_channel_from_another_unit(tmp_path, example_plan, with_recording):
    t = np.arange(0, 30, 0.01)
    write_csv(tmp_path / "k.csv", t, {"P": 75000 + 0 * t}, {"P": "kW"})
    ch = Channel(name="P", unit="MW", scale=0.001)
    test = with_recording(1, "k.csv", {"TU_pelec": ch}, {"disturbance_time_s": 10.0},
                          duration_s=15.0)
    trace = load_bench_test(example_plan, test, tmp_path)
    assert_allclose(trace["TU_pelec"], 75 / 95)


def test_to_pu(example_plan):
    assert_allclose(to_pu(example_plan, "TU_pelec", "MW", [95, 47.5]), [1, 0.5])
    assert_allclose(to_pu(example_plan, "freq_dev", "Hz", [-0.3]), [-0.005])
    assert_allclose(to_pu(example_plan, "freq_dev", "mHz", [300]), [0.005])
    assert_allclose(to_pu(example_plan, "gate", "mm", [12, 262, 512]), [0, 0.5, 1])
    assert_allclose(to_pu(example_plan, "pid_out", "%", [73]), [0.73])
    assert_allclose(to_pu(example_plan, "head", "m", [60, 66]), [1, 1.1])
    assert_allclose(to_pu(example_plan, "flow", "m3/s", [85]), [0.5])
    with pytest.raises(ValueError, match="unit 'MW' does not fit gate \\(allowed: mm, %, pu\\)"):
        to_pu(example_plan, "gate", "MW", [1])


# ----------------------------------------------------------------- bad recordings


@pytest.fixture
def good_file(tmp_path, example_plan):
    return _synthetic_file(tmp_path, example_plan, np.arange(0, 40, 0.01), 12.0)


@pytest.mark.parametrize(
    "mapping, recording, changes, match",
    [
        ({"TU_pelec": ("Pelec", "MW"), "gate": ("G", "mm")}, {}, {},
         "channel 'Pelec' \\(TU_pelec\\) not found; the file has: F, P, G"),
        ({"gate": ("G", "MW")}, {}, {}, "channel 'G' \\(gate\\): unit 'MW' does not fit gate "
         "\\(allowed: mm, %, pu\\)"),
        ({"TU_pelec": ("P", "pu")}, {}, {}, "channel 'P' \\(TU_pelec\\): the file says 'MW', the "
         "plan says 'pu'"),
        ({"TU_pelec": ("P", "MW")}, {}, {}, "cannot find the disturbance instant of test #1: its "
         "injected signal freq_dev is not among the recording's channels \\(TU_pelec\\)"),
        (MAPPING, {}, {"duration_s": 45.0}, "the recording lasts 37.99 s after alignment, test #1 "
         "needs 45 s"),
        (MAPPING, {"disturbance_time_s": 6.0}, {}, "the recording starts 4 s after the record start "
         "of test #1: the disturbance is 6 s into the file, the test puts it at 10 s"),
        (MAPPING, {}, {"start_s": 0.0}, "starts with its disturbance \\(start_s = 0\\)"),
        ({"freq_dev": ("G", "pu")}, {}, {}, "the file says 'mm', the plan says 'pu'"),
    ],
)
def test_bad_mapping(good_file, example_plan, with_recording, mapping, recording, changes, match):
    test = with_recording(1, good_file.name, mapping, recording, **{"duration_s": 20.0, **changes})
    with pytest.raises(RecordingError, match=match) as err:
        load_bench_test(example_plan, test, good_file.parent)
    assert str(good_file) in str(err.value) and "\n" not in str(err.value)


def test_no_recording_or_no_file(tmp_path, example_plan, with_recording):
    with pytest.raises(RecordingError, match="test #1 has no recording in the plan"):
        load_bench_test(example_plan, example_plan.test(1).model_copy(update={"recording": None}),
                        tmp_path)
    test = with_recording(1, "gone.csv", MAPPING)
    with pytest.raises(RecordingError, match="gone.csv: recording file not found"):
        load_bench_test(example_plan, test, tmp_path)


def test_nan_in_a_channel(tmp_path, example_plan, with_recording):
    t = np.arange(0, 40, 0.01)
    p = np.full(t.size, 75.0)
    p[1250:1253] = np.nan
    write_csv(tmp_path / "n.csv", t, {"P": p}, {"P": "MW"})
    test = with_recording(1, "n.csv", {"TU_pelec": ("P", "MW")}, {"disturbance_time_s": 10.0})
    with pytest.raises(RecordingError, match="n.csv: channel 'P' \\(TU_pelec\\): 3 sample\\(s\\) "
                       "are NaN or infinite, the first at t = 12.5 s \\(sample 1251\\), the last "
                       "at t = 12.52 s"):
        load_bench_test(example_plan, test, tmp_path)


def test_unknown_unit_in_the_file(tmp_path, example_plan, with_recording):
    t = np.arange(0, 40, 0.01)
    write_csv(tmp_path / "u.csv", t, {"P": 0 * t}, {"P": "furlong"})
    test = with_recording(1, "u.csv", {"TU_pelec": ("P", "MW")}, {"disturbance_time_s": 10.0})
    with pytest.raises(RecordingError, match="channel 'P' \\(TU_pelec\\): unknown unit 'furlong' "
                       "in the file \\(the plan says MW; known:"):
        load_bench_test(example_plan, test, tmp_path)


def test_disturbance_not_found(tmp_path, example_plan, with_recording):
    t = np.arange(0, 40, 0.01)
    write_csv(tmp_path / "c.csv", t, {"F": 0 * t}, {"F": "Hz"})
    test = with_recording(1, "c.csv", {"freq_dev": ("F", "Hz")}, duration_s=20.0)
    with pytest.raises(RecordingError, match="channel 'F' \\(freq_dev\\) never departs from its "
                       "initial level"):
        load_bench_test(example_plan, test, tmp_path)


# ----------------------------------------------------------------- real recorders' files


def test_a_trigger_before_the_record_is_noted_with_what_was_used(tmp_path, example_plan,
                                                                 with_recording):
    t = np.arange(0, 40, 0.01)
    pu = _pu_signals(t - 12.0)
    u = example_plan.unit
    write_comtrade(tmp_path / "r.cfg", t, {"F": pu["freq_dev"] * u.rated_frequency_hz},
                   {"F": "Hz"}, trigger_time_s=-1.5)
    test = with_recording(1, "r.cfg", {"freq_dev": ("F", "Hz")}, duration_s=20.0)
    trace = load_bench_test(example_plan, test, tmp_path)
    assert trace.disturbance_time_in_file_s == pytest.approx(12.0, abs=0.011)
    notes = " | ".join(trace.notes)
    assert "the trigger time stamp is 1.5 s before the start time stamp" in notes
    assert ("COMTRADE trigger at -1.5 s in the file, before the record's first sample (0 s to "
            "39.99 s): not the disturbance instant") in notes
    assert "found where freq_dev leaves its initial level" in notes
    assert trace.notes[-2].endswith("instead of the COMTRADE trigger")


def test_a_cp1251_recording_mapped_by_its_cyrillic_names(tmp_path, example_plan, with_recording):
    t = np.arange(0, 40, 0.01)
    pu = _pu_signals(t - 12.0)
    u = example_plan.unit
    write_comtrade(tmp_path / "ru.cfg", t,
                   {"Частота": pu["freq_dev"] * u.rated_frequency_hz,
                    "Мощность": pu["TU_pelec"] * u.rated_turbine_power_mw},
                   {"Частота": "Hz", "Мощность": "MW"}, "ГЭС", data_format="BINARY",
                   encoding="cp1251")
    mapping = {"freq_dev": ("Частота", "Hz"), "TU_pelec": ("Мощность", "MW")}
    for recording in ({}, {"encoding": "cp1251"}):
        test = with_recording(1, "ru.cfg", mapping, recording, duration_s=20.0)
        trace = load_bench_test(example_plan, test, tmp_path)
        assert_allclose(trace["TU_pelec"][-1], _pu_signals(np.array([10.0]))["TU_pelec"][0],
                        atol=1e-4)
        assert "cp1251" in trace.notes[0]
    test = with_recording(1, "ru.cfg", {"freq_dev": ("Частото", "Hz")}, duration_s=20.0)
    with pytest.raises(RecordingError, match="ru.cfg: channel 'Частото' \\(freq_dev\\) not found; "
                       "the file has: .*give the recording's encoding if they look garbled"):
        load_bench_test(example_plan, test, tmp_path)


def test_the_recording_encoding_must_be_a_codec():
    from pydantic import ValidationError

    from campaign.plan.schema import Recording

    with pytest.raises(ValidationError, match="unknown text encoding 'cp-1251'; expected a codec "
                       "name such as utf-8, cp1251, gbk, latin-1"):
        Recording(file="r.cfg", channels={}, encoding="cp-1251")
    assert Recording(file="r.cfg", channels={}, encoding="GB2312").encoding == "GB2312"


def test_a_mat_time_axis_is_the_one_that_fits_the_mapping(tmp_path, example_plan, with_recording):
    """The reported file: ``tau`` (301 samples at 10 Hz) is the time; a 2-row matrix whose first
    column increases was taken as a 2-sample time ("resampled from 0.79549 Hz")."""
    import scipy.io

    tau = np.arange(301) / 10.0
    pu = _pu_signals(tau - 12.0)
    u = example_plan.unit
    misleading = np.array([[0.2, 5.0, 3.0, 1.0], [1.457, 2.0, 4.0, 0.5]])  # column 1 increases
    scipy.io.savemat(tmp_path / "r.mat", {
        "settings": misleading, "tau": tau[:, None],
        "P": pu["TU_pelec"][:, None] * u.rated_turbine_power_mw,
        "F": pu["freq_dev"][:, None] * u.rated_frequency_hz,
    })
    test = with_recording(1, "r.mat", {"freq_dev": ("F", "Hz"), "TU_pelec": ("P", "MW")},
                          {"disturbance_time_s": 12.0}, duration_s=25.0)
    trace = load_bench_test(example_plan, test, tmp_path)
    assert "time 'tau' (no variable is named like a time: the only increasing vector or matrix " \
           "row that fits the mapped channels)" in trace.notes[0]
    assert trace.notes[-1] == "resampled linearly from 10 Hz onto 100 Hz"
    assert_allclose(trace["TU_pelec"][::100], _pu_signals(np.arange(26.0) - 10.0)["TU_pelec"],
                    atol=1e-9)
