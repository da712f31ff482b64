"""The checks of a run folder's JSON files when it is opened: one line naming the file and
the key of whatever `campaign` did not write."""

from __future__ import annotations

from pathlib import Path

from ..errors import RunError
from .files import MANIFEST, PLAN_COPY


def _is_int(x) -> bool:
    return isinstance(x, int) and not isinstance(x, bool)


def _check_manifest(path: Path, manifest: dict) -> None:
    def bad(key: str, what: str):
        raise RunError(f"{path}: {key}: {what}; expected the manifest `campaign run` wrote")

    if manifest.get("source") not in ("sim", "bench"):
        bad("source", f"{manifest.get('source')!r}, not 'sim' or 'bench'")
    plan = manifest.get("plan")
    if not isinstance(plan, dict) or not isinstance(plan.get("sha256"), str):
        bad("plan", "missing or without its sha256")
    tests = manifest.get("tests")
    if not isinstance(tests, list) or not tests:
        bad("tests", "missing or not a list of tests")
    seen = set()
    for i, e in enumerate(tests):
        if not isinstance(e, dict):
            bad(f"tests[{i}]", f"a {type(e).__name__}, not an object")
        if not _is_int(e.get("number")) or e["number"] < 1:
            bad(f"tests[{i}].number", f"{e.get('number')!r} is not a test number")
        if e["number"] in seen:
            bad(f"tests[{i}].number", f"test #{e['number']} appears twice")
        seen.add(e["number"])
        if not isinstance(e.get("trace"), str):
            bad(f"tests[{i}].trace", "missing; expected the trace's file name")
        for key in ("sha256",):
            if e.get(key) is not None and not isinstance(e[key], str):
                bad(f"tests[{i}].{key}", "not a string")
        for key in ("initial_conditions",):
            if e.get(key) is not None and not isinstance(e[key], dict):
                bad(f"tests[{i}].{key}", "not an object")
        if e.get("notes") is not None and not (
                isinstance(e["notes"], list) and all(isinstance(n, str) for n in e["notes"])):
            bad(f"tests[{i}].notes", "not a list of strings")
    for key in ("inputs", "reports"):
        if manifest.get(key) is not None and not (
                isinstance(manifest[key], list) and all(isinstance(x, dict) for x in manifest[key])):
            bad(key, "not a list of objects")


def _check_results(path: Path, results: dict, plan, manifest: dict) -> None:
    def bad(key: str, what: str):
        raise RunError(f"{path}: {key}: {what}; expected the results `campaign run` wrote")

    tests = results.get("tests")
    if not isinstance(tests, dict) or not tests:
        bad("tests", "missing, empty or not an object")
    numbers = {t.number for t in plan.tests}
    in_manifest = {e["number"] for e in manifest["tests"]}
    for key, res in tests.items():
        if not key.isdigit() or int(key) not in numbers:
            bad(f"tests.{key}", f"test {key!r} is not in the run's {PLAN_COPY}")
        if int(key) not in in_manifest:
            bad(f"tests.{key}", f"test #{key} has no entry in {MANIFEST}")
        if not isinstance(res, dict):
            bad(f"tests.{key}", f"{'null' if res is None else type(res).__name__}, not an object")
        for sub, kind in (("figures", dict), ("expectations", list), ("observations", list)):
            if res.get(sub) is not None and not isinstance(res[sub], kind):
                bad(f"tests.{key}.{sub}", f"not a{'n object' if kind is dict else ' list'}")
        for j, e in enumerate(res.get("expectations") or []):
            if not isinstance(e, dict) or not isinstance(e.get("verdict"), str):
                bad(f"tests.{key}.expectations[{j}]", "not an expectation with its verdict")


def _check_validation(path: Path, v: dict, numbers: set) -> None:
    def bad(key: str, what: str):
        raise RunError(f"{path}: {key}: {what}; expected what `campaign validate` wrote")

    tests = v.get("tests")
    if not isinstance(tests, list) or not all(_is_int(n) and n in numbers for n in tests):
        bad("tests", "not a list of the plan's test numbers")
    if not isinstance(v.get("verdict"), str):
        bad("verdict", "missing")
    # change_nrmse is nrmse in the validations written before it was renamed
    for key, kind in (("causes", list), ("change_nrmse", dict), ("nrmse", dict),
                      ("ranking", list), ("findings", list), ("warnings", list),
                      ("comparison", dict), ("figures", dict), ("calibration", dict)):
        if v.get(key) is not None and not isinstance(v[key], kind):
            bad(key, f"not a{'n object' if kind is dict else ' list'}")
