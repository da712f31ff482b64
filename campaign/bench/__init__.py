"""Bench import: the files a test bench or a site recorder produces, as the model's signals.

* :func:`read_recording` reads a CSV/TSV, COMTRADE or MAT file onto one time base
  (:class:`RawRecording`, the file's channel names and units);
* :func:`load_bench_test` maps a test's recorded channels to the model's signals, converts
  them to per unit, aligns the disturbance and resamples onto the simulator's grid
  (:class:`BenchTrace`);
* :func:`write_csv`, :func:`write_comtrade` and :func:`write_mat` write recordings (example
  data, round trips).

Every problem with a file is a :class:`~campaign.errors.RecordingError` of one line naming
the file (and the channel).
"""

from .channels import ALLOWED_UNITS, BenchTrace, load_bench_test, normalize_unit, to_pu
from .recording import RawRecording, read_recording
from .write import write_comtrade, write_csv, write_mat

__all__ = [
    "ALLOWED_UNITS",
    "BenchTrace",
    "RawRecording",
    "load_bench_test",
    "normalize_unit",
    "read_recording",
    "to_pu",
    "write_comtrade",
    "write_csv",
    "write_mat",
]
