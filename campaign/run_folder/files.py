"""The run folder's file names, and the small pieces every part uses: checksums, partial
names and atomic writes, paths kept inside the folder, JSON read with its checks, CSV (the
trace's writer, :func:`campaign.trace.write_columns_csv`)."""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import re
import shutil
from pathlib import Path

from ..errors import RunError
from ..trace import write_columns_csv  # noqa: F401  (the run folder's CSV writer)

MANIFEST = "manifest.json"
PLAN_COPY = "plan.yaml"
RESULTS = "results.json"
VALIDATION = "validation.json"
INPUTS = "inputs"
REQUIRED = (MANIFEST, PLAN_COPY, RESULTS)
MAX_JSON_BYTES = 200_000_000
"""A run's JSON files are a few MB at most; a larger one is not a run's."""

_PARTIAL = re.compile(r"^\.(?P<name>.+)\.partial-(?P<pid>\d+)$")


# ------------------------------------------------------------------------ small pieces


def sha256_file(path: Path) -> str:
    """SHA-256 of a file's bytes (hex)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def now_iso() -> str:
    """The time now, UTC, to the second (ISO 8601)."""
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def _pid_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):
        return True  # someone else's process: leave its folder alone
    return True


def remove_stale_partials(parent: Path) -> list[Path]:
    """Remove the ``.<name>.partial-<pid>`` folders and files of processes that have died.

    A run killed hard (SIGKILL, a power cut) cannot clean up after itself; the next run in
    the same folder does. A partial folder of a living process is left alone.

    Returns
    -------
    list of Path
        What was removed.
    """
    removed = []
    try:
        entries = list(Path(parent).iterdir())
    except OSError:
        return removed
    for p in entries:
        m = _PARTIAL.match(p.name)
        if m is None or _pid_alive(int(m["pid"])):
            continue
        try:
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p)
            else:
                p.unlink()
            removed.append(p)
        except OSError:
            pass
    return removed


def partial_name(path: Path) -> Path:
    """The hidden temporary name a file or folder is written under before its rename."""
    return path.with_name(f".{path.name}.partial-{os.getpid()}")


def write_text_atomic(path: Path, text: str) -> None:
    """Write a text file under a temporary name and rename it (never half-written)."""
    tmp = partial_name(path)
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def inside(folder: Path, name: str | os.PathLike, what: str) -> Path:
    """``folder / name``, refused if it leaves the folder (``..``, absolute, a symlink out).

    Raises
    ------
    RunError
        If the path is absolute or resolves outside ``folder``.
    """
    text = str(name)
    if not text or "\x00" in text:
        raise RunError(f"{folder / MANIFEST}: {what}: {text!r} is not a file name")
    candidate = Path(text)
    if candidate.is_absolute() or candidate.drive:
        raise RunError(f"{folder / MANIFEST}: {what}: {text!r} is an absolute path; a run "
                       "folder names only its own files (relative paths inside it)")
    root = folder.resolve()
    resolved = (root / candidate).resolve()
    if not resolved.is_relative_to(root):
        raise RunError(f"{folder / MANIFEST}: {what}: {text!r} leaves the run folder; a run "
                       "folder names only its own files")
    return resolved


def read_json(path: Path) -> dict:
    """A JSON object from a file of the run folder, one line of RunError if it is not one."""
    try:
        size = path.stat().st_size
        if size > MAX_JSON_BYTES:
            raise RunError(f"{path}: {size / 1e6:.0f} MB; expected a run's JSON file "
                           f"(at most {MAX_JSON_BYTES / 1e6:.0f} MB)")
        data = json.loads(path.read_bytes().decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise RunError(f"{path}: not UTF-8 text (byte {exc.start}); expected the JSON file "
                       "campaign wrote") from None
    except json.JSONDecodeError as exc:
        raise RunError(f"{path}:{exc.lineno}: not valid JSON ({exc.msg})") from None
    except RecursionError:
        raise RunError(f"{path}: nested too deeply; expected the JSON file campaign wrote") from None
    except OSError as exc:
        raise RunError(f"{path}: cannot read it ({exc.strerror or exc})") from None
    if not isinstance(data, dict):
        raise RunError(f"{path}: expected a JSON object, found a {type(data).__name__}")
    return data
