"""The "Exported model" chapter, when the run folder has an export (``campaign export``):
the standard model's parameter table as each program reads it, the mapping from the plan's
model, the IEC 61400-27-2 windowed errors of the standard and the validated model against
each test with the verdict against the plan's tolerances, why the failing tests fail, and
per test the overlays of the test, the validated model and the standard model.

It reads the latest export folder (``RUN_DIR/export``, ``export-2``...:
:func:`campaign.export.export.latest_export`): its ``export.json`` and ``<N>.csv``.
"""

from __future__ import annotations

import json

from ..formatting import fmt_fixed
from .figure_list import FigureList, axis_of
from .words import FREQ_LABEL, POWER_LABEL, SIGNAL_TEXT, STROKE_LABEL

PROGRAM_WORDS = {"psse": "PSS/E", "pslf": "PSLF", "cim": "CIM"}
SIGNALS = (("freq_dev", "frequency deviation", FREQ_LABEL),
           ("gate", "gate servomotor stroke", STROKE_LABEL),
           ("TU_pelec", "electric power TU_pelec", POWER_LABEL))


def _pct(x) -> str:
    if x is None or x != x:
        return "–"
    return fmt_fixed(100 * x, 1)


def _sentence(text: str) -> str:
    """``text`` with its first letter in capitals (the rest as it is: names keep theirs)."""
    return text[:1].upper() + text[1:] if text else ""


def _value(x) -> str:
    return "–" if x is None else f"{x:.6g}"


def exported_chapter(run, figures: FigureList) -> dict | None:
    """The chapter's tables and figures (``exported`` in the templates), None when the run
    folder has no export; its figures are added to ``figures``."""
    from ...export.export import EXPORT_JSON, latest_export

    folder = latest_export(run.folder)
    if folder is None:
        return None
    e = json.loads((folder / EXPORT_JSON).read_text(encoding="utf-8"))
    progs = e["formats"]
    heads = []
    for p in progs:
        heads.append(f"{PROGRAM_WORDS[p]} {'CON' if p == 'psse' else 'name'}")
        heads.append(f"{PROGRAM_WORDS[p]} value")
    params = []
    for r in e["parameters"]:
        cells = [r["description"], r["unit"]]
        for p in progs:
            q = r["programs"].get(p)
            cells += [q["name"] if q else "–", _value(q["value"]) if q else "–"]
        base = (r["programs"].get("psse") or next(iter(r["programs"].values()), {})).get(
            "base", "–")
        cells += [base, "fitted" if r["fitted"] else "one to one"]
        params.append(cells)
    errors = []
    for n, by_sig in e["tests"].items():
        for sig, j in by_sig.items():
            s, v = j["standard"], j["validated"]
            errors.append((f"#{n}", SIGNAL_TEXT.get(sig, sig), _pct(s["transient_mae"]),
                           _pct(s["steady_me"]), _pct(s["max_error"]),
                           "within" if s["within"] else "beyond",
                           _pct(v["transient_mae"]), "within" if v["within"] else "beyond"))
    failures = [{"test": f["test"],
                 "what": "; ".join(f"{SIGNAL_TEXT.get(s, s)}: {', '.join(x)}"
                                   for s, x in f["signals"].items()),
                 "why": _sentence("; ".join(f["reasons"]))} for f in e["failures"]]
    fit = e["fit"]
    return {
        "model": e["model"],
        "names": ", ".join(f"{PROGRAM_WORDS[p]} {e['names'][p]}" for p in progs),
        "description": e["description"],
        "folder": folder.name,
        "files": [f.rsplit("/", 1)[-1] for f in e["files"]],
        "bases": {k: f"{v:g}" for k, v in e["bases"].items()},
        "heads": heads,
        "params": params,
        "mapping": e["mapping"],
        "errors": errors,
        "within": e["within"],
        "failures": failures,
        "limitations": e["limitations"],
        "causes": e["causes"],
        "fit": {"evaluations": fit["evaluations"], "seconds": fmt_fixed(fit["seconds"], 1),
                "tests": ", ".join(f"#{n}" for n in fit["tests"]),
                "cost_start": f"{fit['cost_start']:.3g}", "cost": f"{fit['cost']:.3g}"},
        "figures": _figures(run, folder, e, figures),
    }


def _figures(run, folder, e: dict, figures: FigureList) -> list:
    """Each test's overlays: the test (filtered as the methodology filters it, the raw record
    light behind), the validated model and the standard model, with the residuals beneath;
    the gate as its change from the initial stroke; a sweep's over the whole record."""
    import numpy as np
    import pandas as pd

    from .test_figures import filter_words, model_series, record_overlay, test_filter

    out = []
    for n_text, by_sig in e["tests"].items():
        n = int(n_text)
        path = folder / f"{n}.csv"
        if not path.is_file():
            continue
        table = pd.read_csv(path)
        t = table["time_s"].to_numpy()
        test = run.plan.test(n)
        filt = test_filter(test, 1.0 / float(np.median(np.diff(t))))
        window = (0.0, float(t[-1])) if test.mode == "closed_loop" else (
            max(0.0, test.start_s - 5.0), float(min(t[-1], test.start_s + 60.0)))
        if test.disturbance.kind in ("frequency_sweep", "sinus"):
            window = (0.0, float(t[-1]))
        for sig, what, _ in SIGNALS:
            if sig not in by_sig or f"{sig}_measured_pu" not in table.columns:
                continue
            models = [model_series(key, label, t, table[f"{sig}_{key}_pu"].to_numpy(float))
                      for label, key in (("Validated model", "validated"),
                                         (f"{e['model']}", "standard"))
                      if f"{sig}_{key}_pu" in table.columns]
            measured = table[f"{sig}_measured_pu"].to_numpy(float)
            o = record_overlay(sig, "Test", t, measured, models, filt)
            gate = sig == "gate"
            axis = (axis_of("gate", run.plan.unit, change=True, quantity="Gate stroke")
                    if gate else axis_of(sig, run.plan.unit, measured))
            out.append(figures.overlay_plot(
                f"fig-exp-t{n}-{sig.lower()}",
                f"Test #{n}. Test, validated model and {e['model']}: {what}"
                + (" (change from the initial stroke)" if gate else "")
                + f"{filter_words(test, filt, None)}; the residuals (test − model) beneath",
                [o], axis, start_s=test.start_s, window=window, deviation=gate))
    return out
