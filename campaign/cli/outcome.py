"""How a command ends: its result, or one line and an exit code for bad input (2), an
internal error (1, its traceback written to a file), Ctrl-C (130) or SIGTERM (143)."""

from __future__ import annotations

import datetime as _dt
import os
import platform
import signal
import sys
import tempfile
import threading
import traceback
from contextlib import contextmanager
from pathlib import Path

import typer
from typer.exceptions import TyperException

from .. import __version__
from ..errors import CampaignError
from .output import _say


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread: whatever cleans up after Ctrl-C (the runner's
    partial folder) cleans up after it too."""


def _raise_terminated(signum, frame):
    signal.signal(signal.SIGTERM, signal.SIG_IGN)  # a second SIGTERM does not cut the cleanup
    raise _Terminated


@contextmanager
def _sigterm_raises():
    """SIGTERM raises :class:`_Terminated` while a command runs (the library installs no
    handler: only the command line decides what a signal means)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous if previous is not None else signal.SIG_DFL)


def traceback_file(exc: BaseException) -> Path | None:
    """Write an internal error's traceback into the user's log folder (the temporary folder
    if that cannot be written); returns the file, or None if neither can be written."""
    from platformdirs import user_log_dir

    now = _dt.datetime.now()
    name = f"internal-error-{now:%Y%m%d-%H%M%S}-{os.getpid()}.txt"
    text = (f"campaign {__version__}, Python {platform.python_version()}, "
            f"{now.isoformat(timespec='seconds')}\ncommand: {' '.join(sys.argv)}\n\n"
            + "".join(traceback.format_exception(type(exc), exc, exc.__traceback__)))
    for folder in (user_log_dir("campaign", appauthor=False), tempfile.gettempdir()):
        path = Path(folder) / name
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
            return path
        except OSError:
            continue
    return None


@contextmanager
def _outcome():
    """Turn every way a command can end into its line on stderr and its exit code."""
    with _sigterm_raises():
        try:
            yield
        except CampaignError as exc:
            _say(("error:", "bold red"), " ", str(exc))
            raise typer.Exit(2) from None
        except _Terminated:
            _say("terminated (SIGTERM)")
            raise typer.Exit(143) from None
        except KeyboardInterrupt:
            _say("interrupted")
            raise typer.Exit(130) from None
        except (typer.Exit, typer.Abort, TyperException):
            raise  # typer's own exits and usage errors
        except Exception as exc:
            path = traceback_file(exc)
            message = (str(exc).strip().splitlines() or [""])[0]
            where = (f"the traceback is in {path}" if path is not None
                     else "its traceback could not be written")
            _say(("internal error:", "bold red"), f" {type(exc).__name__}"
                 + (f": {message}" if message else "")
                 + f" (a bug in campaign; {where})")
            raise typer.Exit(1) from None
