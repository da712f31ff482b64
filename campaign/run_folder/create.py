"""A run folder created whole or not at all, with copies of the files its plan names."""

from __future__ import annotations

import datetime as _dt
import os
import shutil
from collections.abc import Callable, Iterable
from pathlib import Path, PurePosixPath

from ..errors import RunError
from .files import INPUTS, partial_name, remove_stale_partials, sha256_file


def default_run_folder(plan_path: str | Path, runs_root: str | Path = "runs") -> Path:
    """``runs/<plan name>-<YYYYmmdd-HHMMSS>``, with a suffix if that exists already."""
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    base = Path(runs_root) / f"{Path(plan_path).stem}-{stamp}"
    folder, n = base, 1
    while folder.exists():
        n += 1
        folder = base.with_name(f"{base.name}-{n}")
    return folder


def create_folder(folder: Path, write: Callable[[Path], None]) -> None:
    """Make ``folder`` complete or not at all: ``write(tmp)`` fills a hidden temporary folder
    that is renamed to ``folder`` at the end, and removed if anything fails or interrupts.

    Stale temporary folders of dead processes beside it are removed first.

    Raises
    ------
    RunError
        If the folder exists (never overwritten), or the disk refuses.
    """
    if folder.exists():
        raise RunError(f"{folder}: the run folder exists already; runs are never overwritten, "
                       "choose another --out")
    try:
        folder.parent.mkdir(parents=True, exist_ok=True)
        remove_stale_partials(folder.parent)
        tmp = partial_name(folder)
        if tmp.exists():
            shutil.rmtree(tmp)
        tmp.mkdir()
    except OSError as exc:
        raise RunError(f"{folder}: cannot create the run folder ({exc.strerror or exc})") from None
    try:
        write(tmp)
        if folder.exists():
            raise RunError(f"{folder}: appeared while the run was written; not overwritten")
        tmp.rename(folder)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise RunError(f"{folder}: cannot write the run folder ({exc.strerror or exc}); "
                       "nothing was kept") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _leading_ups(parts: tuple[str, ...]) -> int:
    n = 0
    for p in parts:
        if p != "..":
            break
        n += 1
    return n


def copy_inputs(tmp: Path, plan_dir: Path,
                files: Iterable[tuple[str, Path]]) -> tuple[str, list[dict]]:
    """Copy the files the plan names into ``inputs/``, at their place relative to the plan.

    ``files`` are ``(name as the plan gives it, file on disk)``. The plan's own folder is
    mirrored as ``inputs/<the plan folder's last names>``, as deep as the plan's ``..`` need,
    so that each name resolves from the mirror to its copy (``campaign run RUN_DIR``).
    Absolute names are recorded by their path and checksum only.

    Returns
    -------
    mirror : str
        The mirror of the plan's folder, relative to the run folder (``inputs`` mostly).
    entries : list of dict
        One per file: ``declared`` (the plan's name), ``file`` (where it was read), ``copy``
        (relative to the run folder, or None) and ``sha256``.
    """
    files = list(files)
    normal = {d: PurePosixPath(os.path.normpath(str(d).replace("\\", "/"))) for d, _ in files}
    plan_parts = plan_dir.resolve().parts[1:]
    depth = min(len(plan_parts), max(
        (_leading_ups(p.parts) for p in normal.values() if not p.is_absolute()), default=0))
    anchor = list(plan_parts[len(plan_parts) - depth:]) if depth else []
    entries, seen = [], set()
    for declared, source in files:
        p = normal[declared]
        copy = None
        if not p.is_absolute() and _leading_ups(p.parts) <= depth:
            parts = list(anchor)
            for part in p.parts:
                if part == "..":
                    parts.pop()
                else:
                    parts.append(part)
            copy = str(PurePosixPath(INPUTS, *parts))
            target = tmp / copy
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target)
        if (str(source), copy) in seen:
            continue
        seen.add((str(source), copy))
        entries.append({"declared": str(declared), "file": str(source), "copy": copy,
                        "sha256": sha256_file(source)})
    return str(PurePosixPath(INPUTS, *anchor)), entries
