"""The manifest updated in place, and the earlier validations kept aside (never lost)."""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from pathlib import Path

from .files import MANIFEST, VALIDATION, read_json, write_text_atomic


def update_manifest(folder: Path, change: Callable[[dict], None]) -> dict:
    """Read the manifest, apply ``change`` to it, write it back atomically."""
    manifest = read_json(folder / MANIFEST)
    change(manifest)
    write_text_atomic(folder / MANIFEST, json.dumps(manifest, indent=2, default=str) + "\n")
    return manifest


def _numbered(folder: Path) -> int:
    k = 1
    while (folder / f"validation-{k}.json").exists() or (folder / f"validation-{k}").exists():
        k += 1
    return k


def keep_earlier_validation(folder: Path) -> str | None:
    """Move ``validation.json`` and its overlays aside as ``validation-<k>`` (never lost).

    Returns
    -------
    str or None
        What was kept, for the user (None if there was no earlier validation).
    """
    current = folder / VALIDATION
    if not current.exists():
        return None
    k = _numbered(folder)
    try:
        earlier = json.loads(current.read_text(encoding="utf-8"))
        tests = ", ".join(f"#{n}" for n in earlier.get("tests", []))
        desc = f"tests {tests}, verdict {earlier.get('verdict')}, {earlier.get('created', 'undated')}"
    except (OSError, ValueError, AttributeError, TypeError):
        desc = "unreadable"
    os.replace(current, folder / f"validation-{k}.json")
    if (folder / "validation").is_dir():
        os.replace(folder / "validation", folder / f"validation-{k}")
    return f"{VALIDATION} ({desc}) kept as validation-{k}.json"
