"""Run ``campaign`` under a pseudo-terminal, as a user's terminal runs it, and read what it drew.

stdout and stderr are the pty's slave side, so that rich sees a terminal on both (progress on
stderr is drawn); the window is ``columns`` wide and ``COLUMNS`` says the same.
"""

from __future__ import annotations

import fcntl
import os
import pty
import re
import struct
import subprocess
import sys
import termios
import time
from dataclasses import dataclass
from pathlib import Path

# CSI sequences (colours, cursor moves, erase line), OSC sequences (hyperlinks, titles)
ANSI = re.compile(r"\x1b\[[0-?]*[ -/]*[@-~]|\x1b\][^\x07\x1b]*(?:\x07|\x1b\\)|\x1b[=>]")
CLOCK = re.compile(r"\b(\d+):(\d\d):(\d\d)\s*$")

CHILD = """\
import sys
from pathlib import Path
import campaign.cli as cli
if sys.argv[1]:
    cli.demo.example_plan = lambda: Path(sys.argv[1])  # the demo on a short plan
cli.app(args=sys.argv[2:], prog_name="campaign")
"""


@dataclass
class Drawn:
    """What a command drew on its terminal."""

    returncode: int
    raw: str
    seconds: float

    @property
    def segments(self) -> list[str]:
        """The text drawn from the start of a line to its end or a carriage return, without
        escape sequences: the terminal's lines, and each frame of a progress line."""
        return [s for s in re.split(r"\r\n|\r|\n", ANSI.sub("", self.raw)) if s.strip()]

    @property
    def progress(self) -> list[str]:
        """The frames of the progress line (they end with the running clock)."""
        return [s for s in self.segments if CLOCK.search(s)]

    @property
    def lines(self) -> list[str]:
        """Everything but the progress frames."""
        return [s for s in self.segments if not CLOCK.search(s)]

    def clocks(self) -> list[int]:
        """The clock of every progress frame, in seconds."""
        out = []
        for s in self.progress:
            h, m, sec = map(int, CLOCK.search(s).groups())
            out.append(3600 * h + 60 * m + sec)
        return out


def run_in_terminal(args: list[str], cwd: Path, columns: int = 80, example_plan: Path | None = None,
                    timeout_s: float = 300.0) -> Drawn:
    """Run ``campaign ARGS`` in ``cwd`` on a pty ``columns`` wide; what it drew."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 50, columns, 0, 0))
    env = {k: v for k, v in os.environ.items() if k not in ("NO_COLOR", "FORCE_COLOR", "CI")}
    env.update(COLUMNS=str(columns), LINES="50", TERM="xterm-256color")
    t0 = time.monotonic()
    proc = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(example_plan or ""), *map(str, args)],
        cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=slave, stderr=slave,
        close_fds=True, start_new_session=True,
    )
    os.close(slave)
    chunks = []
    try:
        while True:
            try:
                data = os.read(master, 65536)
            except OSError:  # EIO: the child closed its side
                break
            if not data:
                break
            chunks.append(data)
            if time.monotonic() - t0 > timeout_s:
                proc.kill()
                raise TimeoutError(f"campaign {' '.join(map(str, args))}: over {timeout_s} s")
    finally:
        os.close(master)
        returncode = proc.wait(timeout=30)
    return Drawn(returncode, b"".join(chunks).decode("utf-8", "replace"),
                 time.monotonic() - t0)
