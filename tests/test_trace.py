"""One Trace type: simulated, imported and read back, with one CSV writer and reader."""

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from campaign.bench import BenchTrace
from campaign.errors import RunError
from campaign.run_folder import Trace as RunFolderTrace
from campaign.run_folder import read_trace as run_folder_read_trace
from campaign.simulator import SimulationResult, simulate
from campaign.trace import Trace, read_trace


def test_every_trace_type_is_a_trace():
    assert issubclass(SimulationResult, Trace) and issubclass(BenchTrace, Trace)
    assert RunFolderTrace is Trace and run_folder_read_trace is read_trace


def test_a_trace_written_reads_back_to_7_digits(tmp_path):
    t = np.arange(5) / 100.0
    tr = Trace(t, {"gate": np.linspace(0.5, 0.6, 5), "TU_pelec": np.full(5, 1 / 3)},
               start_s=0.02, test_number=4)
    tr.write_csv(tmp_path / "trace.csv")
    text = (tmp_path / "trace.csv").read_text()
    assert text.splitlines()[:2] == ["time_s,gate_pu,TU_pelec_pu", "0,0.5,0.3333333"]
    back = read_trace(tmp_path / "trace.csv", start_s=0.02, test_number=4)
    assert list(back.signals) == ["gate", "TU_pelec"]
    assert_array_equal(back.time_s, t)
    assert back["TU_pelec"][0] == 0.3333333 and back.get("head") is None
    assert back.start_s == 0.02 and back.test_number == 4 and back.fs_hz == pytest.approx(100)
    assert list(tr.to_pandas().columns) == list(tr.columns()) == ["time_s", "gate_pu",
                                                                  "TU_pelec_pu"]


def test_a_simulation_writes_the_table_of_every_signal(tmp_path, example_plan):
    r = simulate(example_plan, 1, duration_s=12.0)
    assert r.test_number == 1 and r.start_s == 10.0 and r.stop_time_s is None and r.notes == []
    r.write_csv(tmp_path / "t.csv")
    back = read_trace(tmp_path / "t.csv")
    assert list(back.signals) == list(r.signals)
    for k, v in r.signals.items():
        assert np.allclose(back[k], v, rtol=1e-6, atol=1e-12)


def test_a_trace_that_is_not_one_is_one_line(tmp_path):
    (tmp_path / "x.csv").write_text("time_s,gate_pu\n0,a\n1,b\n")
    with pytest.raises(RunError, match=r"x.csv: column 'gate_pu' holds text; expected numbers"):
        read_trace(tmp_path / "x.csv")
    with pytest.raises(RunError, match=r"no such trace"):
        read_trace(tmp_path / "none.csv")
