"""Signals to a running ``campaign run``: SIGTERM cleans up as Ctrl-C (SIGINT) does.

The run is a real process; its trace writer waits after the first trace, so that the signal
comes while the partial folder ``.out.partial-PID`` is on disk.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest
from plan.cases import leftovers, short_plan

CHILD = """\
import signal
import sys
import time

import campaign.runner as runner

# a test runner started in the background (nohup ... &) passes SIGINT on ignored, and Python
# then keeps it ignored: the child answers Ctrl-C as a terminal's process does
signal.signal(signal.SIGINT, signal.default_int_handler)

real = runner.write_trace


def write_then_wait(trace, path):
    real(trace, path)
    time.sleep(120)  # the signal comes now


runner.write_trace = write_then_wait
from campaign.cli import app

app(args=sys.argv[1:], prog_name="campaign")
"""


@pytest.mark.parametrize("signum, code, line", [
    (signal.SIGTERM, 143, "terminated (SIGTERM)"),
    (signal.SIGINT, 130, "interrupted"),
])
def test_signal_during_a_run_leaves_no_partial_folder(signum, code, line, tmp_path):
    plan_path = short_plan(tmp_path)
    proc = subprocess.Popen(
        [sys.executable, "-c", CHILD, "run", str(plan_path), "--tests", "1,4", "--out", "out"],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    try:
        deadline = time.monotonic() + 120
        while not list(tmp_path.glob(".out.partial-*/tests/*/trace.csv")):
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "the run never started writing"
            time.sleep(0.05)
        assert leftovers(tmp_path) == [f".out.partial-{proc.pid}"]
        proc.send_signal(signum)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == code, err
    assert err.splitlines() == [line]
    assert out == ""
    assert leftovers(tmp_path) == []  # neither out nor .out.partial-<pid>
