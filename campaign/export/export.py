"""``campaign export``: a validated run's unit as a standard governor-turbine model.

The one entry point is :func:`export_run`: it reads the run folder and its
``validation.json``, builds the validated model (:func:`campaign.export.fit.validated_plan`),
fits the standard model to it on the run's tests (:func:`campaign.export.fit.fit_standard`),
simulates the fitted model at the plan's step, judges it against the recorded tests with the
plan's tolerances (:func:`campaign.validation.tolerance.judge_signal`, the IEC 61400-27-2
windowed errors), says why a test fails (:func:`campaign.export.mapping.limitations`) and
writes the files:

* ``RUN_DIR/export/`` by default (``export-2/``, ``export-3/``... when an earlier export is
  there: never overwritten), holding ``<model>.dyr``, ``<model>.dyd`` (HYGOV only),
  ``<model>.xml`` (CIM), ``export.json`` (what the terminal and the report show) and
  ``<N>.csv`` per test (time, then per compared signal the measured, validated and standard
  model's traces, per unit on the campaign's bases);
* or, with ``out``, the one file asked for (refused if it exists).
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import numpy as np

from ..progress import Progress, no_progress
from ..run_folder import VALIDATION, now_iso, open_run, partial_name, read_json
from ..trace import write_columns_csv
from ..validation.replay import replay
from ..validation.tolerance import judge_signal, judging
from . import bases, formats
from .fit import fit_standard, validated_plan
from .mapping import MAPPING, limitations
from .models import MODELS, PER_TURBINE, TURBINE, StandardModel
from .simulate import ExportError, simulate_standard

FORMATS = ("psse", "pslf", "cim", "all")
"""``--format``: one program's file, or every one the model has."""

FOLDER = "export"
EXPORT_JSON = "export.json"


def model_named(name: str) -> StandardModel:
    """The standard model of ``--model NAME`` (case-insensitive)."""
    model = MODELS.get(str(name).upper())
    if model is None:
        raise ExportError(f"--model {name}: unknown standard model; expected one of "
                          f"{', '.join(m.lower() for m in MODELS)}")
    return model


def programs_of(model: StandardModel, fmt: str) -> list[str]:
    """The programs whose files ``--format`` asks for."""
    if fmt not in FORMATS:
        raise ExportError(f"--format {fmt}: unknown format; expected one of "
                          f"{', '.join(FORMATS)}")
    if fmt == "all":
        return [p for p in bases.PROGRAMS if p != "pslf" or model.pslf]
    if fmt == "pslf" and not model.pslf:
        raise ExportError(f"--format pslf: {model.name} has no PSLF record here; expected "
                          "--model hygov for PSLF (hygov), or --format psse or cim")
    return [fmt]


def _folder_for(run_dir: Path) -> Path:
    """``RUN_DIR/export``, or the first free ``export-<k>``: an export is never replaced."""
    path, k = run_dir / FOLDER, 1
    while path.exists():
        k += 1
        path = run_dir / f"{FOLDER}-{k}"
    return path


def latest_export(run_dir: Path) -> Path | None:
    """The run folder's latest export folder holding an ``export.json``, or None."""
    found = []
    for p in Path(run_dir).glob(f"{FOLDER}*"):
        tail = p.name[len(FOLDER):]
        if (p / EXPORT_JSON).is_file() and (tail == "" or (tail[:1] == "-"
                                                             and tail[1:].isdigit())):
            found.append((int(tail[1:]) if tail else 1, p))
    return max(found)[1] if found else None


def _judgement(j) -> dict:
    return {"transient_mae": j.transient_mae, "steady_me": j.steady_me,
            "max_error": j.max_error, "max_error_time_s": j.max_error_time_s,
            "initial_pu": j.initial_pu, "within": j.within, "failed": list(j.failed)}


def _comments(model: StandardModel, plan, program: str, run_dir: Path) -> list[str]:
    unit = plan.unit
    pt, mva = unit.rated_turbine_power_mw, unit.rated_mva
    # the run by its unit and folder name (a full path is the exporting machine's own)
    common = (f"{model.name} fitted by campaign export to the validated model of "
              f"{plan.campaign.plant}, {plan.campaign.unit} (run {run_dir.resolve().name}, "
              f"{now_iso()}).")
    if program == "psse":
        powers = ", ".join(p.name for p in model.params if p.base == TURBINE)
        inverse = ", ".join(p.name for p in model.params if p.base == PER_TURBINE)
        return [common,
                f"Powers on the machine base {mva:g} MVA: the methodology's values on the "
                f"rated turbine power {pt:g} MW were multiplied by {pt:g}/{mva:g} ({powers})"
                + (f", the droop on the power ({inverse}) divided by it." if inverse else "."),
                "Gate in pu of the servomotor's 0-100 % stroke, speed in pu of the rated "
                "frequency, times in s."]
    word = "mwcap" if program == "pslf" else "mwbase"
    return [common, f"Powers on {word} = the rated turbine power {pt:g} MW (the methodology's "
            f"base; the machine is {mva:g} MVA): no conversion.",
            "Gate in pu of the servomotor's 0-100 % stroke, speed in pu of the rated "
            "frequency, times in s."]


def export_run(run_dir: str | Path, model: str = "hygov", fmt: str = "all",
               out: str | Path | None = None, progress: Progress | None = None,
               max_evaluations: int | None = None) -> dict:
    """Fit a standard model to a validated run and write it (see module).

    Returns
    -------
    dict
        What ``export.json`` holds: the model, the files written, the parameter table as each
        program reads it, the fit (start and end cost, evaluations, time), per test and
        signal the windowed errors of the standard and the validated model against the
        recording with the verdict, and why the tests that fail do.
    """
    run_dir = Path(run_dir)
    progress = progress or no_progress
    std = model_named(model)
    programs = programs_of(std, fmt)
    if out is not None:
        out = Path(out)
        if len(programs) != 1:
            raise ExportError("--out FILE: needs one --format (psse, pslf or cim), not all")
        if out.exists():
            raise ExportError(f"--out {out}: exists already; not overwritten")
        if not out.parent.is_dir():
            raise ExportError(f"--out {out}: no folder {out.parent}")
    progress("Reading the run", 0, None, str(run_dir))
    run = open_run(run_dir, results=False)
    if run.validation is None:
        raise ExportError(f"{run_dir}: no {VALIDATION}; run campaign validate {run_dir} first "
                          "(the export fits the validated model)")
    plan = run.plan
    validation = read_json(run_dir / VALIDATION)
    validated = validated_plan(plan, validation)
    numbers = [n for n in validation.get("tests") or []
               if any(e["number"] == n for e in run.manifest["tests"])]
    traces = {n: run.trace(n) for n in numbers}

    progress("Replays", 0, len(numbers), "the validated model")
    targets = {}
    for i, n in enumerate(numbers):
        targets[n] = replay(validated, validated.test(n), traces[n])
        progress("Replays", i + 1, len(numbers), f"#{n}")
    kwargs = {} if max_evaluations is None else {"max_evaluations": max_evaluations}
    fit = fit_standard(std, plan, validated, traces, numbers, progress=progress,
                       targets=targets, **kwargs)

    progress("Judging", 0, len(fit.tests))
    tol = validated.validation
    tests, overlays = {}, {}
    for i, n in enumerate(fit.tests):
        test = validated.test(n)
        sim = simulate_standard(std, fit.values, validated, test, traces[n])
        tr = traces[n]
        by_sig, cols = {}, {"time_s": tr.time_s}
        for sig in fit.signals[n]:
            kw = judging(validated, test, sig)
            j_std = judge_signal(tr.time_s, tr.signals[sig], sim.signals[sig], test.start_s,
                                 tol.tolerance_of(sig), **kw)
            j_val = judge_signal(tr.time_s, tr.signals[sig], targets[n].signals[sig],
                                 test.start_s, tol.tolerance_of(sig), **kw)
            by_sig[sig] = {"standard": _judgement(j_std), "validated": _judgement(j_val)}
            cols[f"{sig}_measured_pu"] = tr.signals[sig]
            cols[f"{sig}_validated_pu"] = targets[n].signals[sig]
            cols[f"{sig}_standard_pu"] = sim.signals[sig]
        tests[n] = by_sig
        overlays[n] = cols
        progress("Judging", i + 1, len(fit.tests), f"#{n}")

    why = limitations(std, plan, validated, fit.tests, fit.values)
    failures = []
    for n, by_sig in tests.items():
        bad = {s: j["standard"]["failed"] for s, j in by_sig.items()
               if not j["standard"]["within"]}
        if bad:
            failures.append({"test": n, "signals": bad,
                             "reasons": why.get(n, []) + why.get(0, [])})
    unit = plan.unit
    table = []
    for p, v in zip(std.params, fit.values, strict=True):
        row = {"name": p.name, "description": p.description, "unit": p.unit,
               "fitted": p.name in std.fitted, "start": float(
                   fit.start[std.index(p.name)]), "value": float(v), "programs": {}}
        for prog in programs:
            key = {"psse": p.name, "pslf": p.pslf, "cim": p.cim}[prog]
            if prog == "cim" and not p.cim:
                continue
            row["programs"][prog] = {"name": key, "base": bases.base_words(unit, p.base, prog),
                                     "value": formats.printed(
                                         float(v) * bases.factor(unit, p.base, prog))}
        table.append(row)
    result = {
        "run": str(run_dir),
        "created": now_iso(),
        "model": std.name,
        "names": {"psse": std.psse, "pslf": std.pslf, "cim": std.cim},
        "description": std.description,
        "formats": programs,
        "bases": {"rated_turbine_power_mw": unit.rated_turbine_power_mw,
                  "rated_mva": unit.rated_mva},
        "validation_verdict": validation.get("verdict"),
        "causes": [c["name"] for c in validation.get("causes") or []],
        "parameters": table,
        "fit": {"tests": fit.tests, "evaluations": fit.evaluations,
                "seconds": round(fit.seconds, 2), "cost_start": fit.cost_start,
                "cost": fit.cost, "message": fit.message, "signals": fit.signals},
        "tests": tests,
        "within": not failures,
        "failures": failures,
        "limitations": why.get(0, []),
        "mapping": [list(r) for r in MAPPING],
        "files": [],
        "folder": None,
    }
    texts = {}
    for prog in programs:
        values = bases.to_program(std, fit.values, unit, prog)
        comments = _comments(std, plan, prog, run_dir)
        if prog == "psse":
            texts[prog] = formats.write_dyr(std, values, comments)
        elif prog == "pslf":
            texts[prog] = formats.write_dyd(std, values, comments, unit.rated_turbine_power_mw)
        else:
            texts[prog] = formats.write_cim(std, values, comments, unit.rated_turbine_power_mw,
                                            f"{plan.campaign.unit} {std.name}",
                                            # the identifiers follow the unit, not the folder
                                            f"{plan.campaign.plant}/{plan.campaign.unit}:"
                                            f"{std.name}")
    progress("Writing", 0, None)
    if out is not None:
        tmp = partial_name(out)
        tmp.write_text(texts[programs[0]], encoding="utf-8")
        os.replace(tmp, out)
        result["files"] = [str(out)]
        return result
    folder = _folder_for(run_dir)
    tmp = partial_name(folder)
    try:
        tmp.mkdir()
        for prog, text in texts.items():
            name = f"{std.name.lower()}{formats.EXTENSIONS[prog]}"
            (tmp / name).write_text(text, encoding="utf-8")
            result["files"].append(str(folder / name))
        for n, cols in overlays.items():
            write_columns_csv(tmp / f"{n}.csv", {k: np.asarray(v) for k, v in cols.items()})
        result["folder"] = str(folder)
        (tmp / EXPORT_JSON).write_text(json.dumps(_plain(result), indent=1), encoding="utf-8")
        os.replace(tmp, folder)
    except OSError as exc:
        raise ExportError(f"{folder}: cannot write the export ({exc.strerror or exc})") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    result["files"].append(str(folder / EXPORT_JSON))
    return _plain(result)


def _plain(x):
    """JSON-ready: integer keys as strings, NaN as None."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, float) and not np.isfinite(x):
        return None
    if isinstance(x, np.floating):
        return _plain(float(x))
    if isinstance(x, np.integer):
        return int(x)
    return x
