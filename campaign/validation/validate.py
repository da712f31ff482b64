"""``campaign validate``: replay a bench run on the plan's model, compare, calibrate,
diagnose, and say what the simulation gets wrong.

The one entry point is :func:`validate_run`; it writes ``RUN_DIR/validation.json`` (a
:class:`~.records.Validation`) and the overlay traces ``RUN_DIR/validation/<N>.csv``
(measured, plan model, extended model, classical model) for the report.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
from pathlib import Path

import numpy as np
import yaml

from ..analysis.results import analyse_test
from ..errors import CampaignError
from ..plan.schema import Plan
from ..progress import Progress, no_progress
from ..results_io import dumps, to_json
from ..run_folder import (
    VALIDATION,
    keep_earlier_validation,
    mark_stale_reports,
    now_iso,
    open_run,
    partial_name,
    read_json,
    remove_stale_partials,
    sha256_file,
    update_manifest,
    write_columns_csv,
)
from . import hypotheses as hyp
from .compare import compare_signal
from .diagnose import Diagnosis, diagnose
from .fit import Dataset, fit_parameters, signals_of
from .operating import identify
from .records import (
    Calibration,
    Cause,
    ChangeNrmse,
    Cost,
    IdentifiedRecord,
    Judgement,
    Judgements,
    Misfit,
    ModelComparisons,
    ModelFigures,
    Remainder,
    Trial,
    Validation,
)
from .replay import replay
from .tolerance import FIGURE_WORDS

OVERLAY_SIGNALS = ("freq_dev", "pid_out", "gate", "TU_pelec", "Sim_pmec", "Sim_pelec", "head",
                   "flow")
"""The signals of a validation overlay (``validation/<N>.csv``) that the test recorded: the
report's validation figures and its closed loop figures (Figures 18-20) draw them."""

CHANGE_NRMSE_DEFINITION = ("RMS of (simulated - measured) changes from their pre-disturbance "
                           "levels after the disturbance, over the measured range after it")


class ValidationError(CampaignError):
    """A run cannot be validated (not a bench run, missing traces, bad --tests)."""


def read_run(run_dir: Path) -> tuple[Plan, dict, dict]:
    """The plan, the manifest and the traces of a run folder (checked on the way)."""
    run = open_run(run_dir, results=False)
    return run.plan, run.manifest, {e["number"]: run.trace(e["number"])
                                    for e in run.manifest["tests"]}


def calibrate(plan: Plan, traces: dict, tests=None) -> dict:
    """Fit the plan's uncertain parameters over the tests at once (least squares).

    ``plan`` is the model to calibrate: the plan's, or the one the diagnosis extended.

    Returns the plan's and the fitted values, their uncertainties and warnings for the
    parameters the tests cannot identify (with the test that would).
    """
    ds = Dataset.build(plan, traces, tests)
    params = [hyp.PLAN_PARAMETERS[name] for name in hyp.calibrated(plan)]
    names = [p.name for p in params]
    start = [float(np.clip(p.start(plan), p.lower, p.upper)) for p in params]
    fit = fit_parameters(ds, lambda v: hyp.set_plan_values(plan, v), names,
                         [p.lower for p in params], [p.upper for p in params], start,
                         max_iterations=6, identified_by={p.name: p.identified_by for p in params})
    paths = {".".join(p.path): p.name for p in params if p.path}
    paths.update({"grid.reactance_pu": "grid_reactance_pu", "grid.damping_pu": "grid_damping_pu"})
    return {
        "plan": dict(zip(names, start, strict=True)),
        "fitted": fit.values,
        "uncertainty": fit.uncertainty,
        "warnings": fit.warnings,
        "guesses": {g: paths.get(g) if paths.get(g) in names else None for g in plan.guesses},
    }


def _evidence(name: str, plan: Plan, traces: dict, sims: dict, values: dict, tests,
              library) -> str:
    """A sentence of what the measurements show that the plan's model does not."""
    h = {x.name: x for x in library}[name]
    text = h.evidence(plan, traces, sims, values, tests) if h.evidence else None
    return text or f"Signature: {h.signature}."


def _comparison(plan, test, trace, sim) -> dict:
    """The comparison figures of a test's compared signals, by signal."""
    return {sig: compare_signal(trace.time_s, trace.signals[sig], sim.signals[sig],
                                test.start_s)
            for sig in signals_of(test, trace)}


def validate_run(
    run_dir: str | Path,
    tests=None,
    write_plan: str | Path | None = None,
    progress: Progress | None = None,
    workers: int | None = None,
    library=hyp.LIBRARY,
) -> dict:
    """Validate the plan's model against a bench run; write ``validation.json``.

    Parameters
    ----------
    run_dir : path
        A run folder made with ``campaign run --source bench``.
    tests : list of int, optional
        The tests to use (all the run's if absent).
    write_plan : path, optional
        Write the plan with the fitted extensions switched on there (must not exist).
    progress : callable(stage, done, total, item), optional
        Told each stage: reading the run, the diagnosis' rounds and hypotheses, the replays,
        the calibration, the comparisons, writing (see :mod:`campaign.progress`).

    Returns
    -------
    dict
        What ``validation.json`` holds, as JSON (:func:`campaign.results_io.from_json` types
        it as a :class:`~.records.Validation`), and ``extended_plan``: the plan written.
    """
    run_dir = Path(run_dir)
    progress = progress or no_progress
    progress("Reading the run", 0, None, str(run_dir))
    run = open_run(run_dir, results=False)
    plan, manifest = run.plan, run.manifest
    traces = {e["number"]: run.trace(e["number"]) for e in manifest["tests"]}
    if manifest.get("source") != "bench":
        raise ValidationError(f"{run_dir}: a {manifest.get('source')} run; validation needs a "
                              "bench run (campaign run PLAN --source bench)")
    if tests is not None:
        missing = sorted(set(tests) - set(traces))
        if missing:
            raise ValidationError(f"--tests: #{', #'.join(map(str, missing))} not in the run "
                                  f"(it has {', '.join(f'#{n}' for n in sorted(traces))})")
        traces = {n: traces[n] for n in tests}
    if write_plan is not None and Path(write_plan).exists():
        raise ValidationError(f"--write-plan {write_plan}: exists already; not overwritten")
    numbers = sorted(traces)
    _check_filter(plan, run, numbers)

    diag: Diagnosis = diagnose(plan, traces, numbers, library=library, progress=progress,
                               workers=workers)
    progress("Replays", 0, 3, "the plan's model")
    base_sims = {n: replay(plan, plan.test(n), traces[n]) for n in numbers}
    progress("Replays", 1, 3, "the extended model")
    ext_sims = {n: replay(diag.plan, diag.plan.test(n), traces[n]) for n in numbers}
    progress("Replays", 2, 3, "the classical model")
    classical = {n: replay(plan, plan.test(n), traces[n], turbine_model="ieee") for n in numbers}
    progress("Replays", 3, 3)
    progress("Calibration", 0, None)
    calibration = calibrate(diag.plan, traces, numbers)

    by_name = {h.name: h for h in library}
    evidence = {name: _evidence(name, plan, traces, base_sims, values, numbers, library)
                for name, values in diag.causes.items()}
    causes = [Cause(name=name, parameters=values, uncertainty=diag.uncertainty.get(name, {}),
                    estimate=diag.estimates.get(name, values),
                    evidence=evidence[name], signature=by_name[name].signature)
              for name, values in diag.causes.items()]
    change_nrmse, gain, comparison, figures = {}, {}, {}, {}
    for i, n in enumerate(numbers):
        progress("Comparison", i, len(numbers), f"#{n}")
        test = plan.test(n)
        change_nrmse[n], gain[n] = {}, {}
        for sig, b in diag.baseline_nrmse.get(n, {}).items():
            e = diag.extended_nrmse.get(n, {}).get(sig, b)
            change_nrmse[n][sig] = ChangeNrmse(baseline=b, extended=e)
            gain[n][sig] = b - e
        comparison[n] = ModelComparisons(
            baseline=_comparison(plan, test, traces[n], base_sims[n]),
            extended=_comparison(plan, test, traces[n], ext_sims[n]),
            classical=_comparison(plan, test, traces[n], classical[n]))
        figures[n] = ModelFigures(
            measured=analyse_test(plan, test, traces[n].time_s, traces[n].signals).figures,
            baseline=analyse_test(plan, test, base_sims[n].time_s, base_sims[n].signals).figures)
    progress("Comparison", len(numbers), len(numbers))
    identified = [IdentifiedRecord(**dataclasses.asdict(x)) for x in identify(
        plan, traces, {"plan": base_sims, "extended": ext_sims}, numbers)]
    validation = Validation(
        run=str(run_dir),
        created=now_iso(),
        tests=numbers,
        verdict=diag.verdict,
        causes=causes,
        change_nrmse=change_nrmse,
        change_nrmse_definition=CHANGE_NRMSE_DEFINITION,
        gain=gain,
        findings=_findings(diag, evidence, numbers),
        warnings=run.warnings + diag.warnings + calibration["warnings"],
        ranking=[
            Trial(name=t.name, round=t.round, delta_bic=t.delta_bic,
                  residual_share_removed=t.excess_share,
                  cross_validation=f"{t.cv_wins}/{t.cv_tests}", kept=t.kept,
                  parameters=t.values, uncertainty=t.uncertainty, reasons=t.reasons,
                  per_test=t.per_test, correlation=t.correlation,
                  significance=t.significance, effect_share=t.effect_share,
                  conventions=t.conventions, convention_amounts=t.convention_amounts,
                  corrected=t.corrected)
            for t in sorted(diag.trials, key=lambda t: (t.round, t.delta_bic))
        ],
        tolerance=plan.validation.model_dump(mode="json"),
        judgement={n: {sig: Judgements(baseline=_judgement(j),
                                       extended=_judgement(diag.extended_judgement[n][sig]))
                       for sig, j in by_sig.items()}
                   for n, by_sig in diag.baseline_judgement.items()},
        remainder=[Remainder(**r) for r in diag.remainder],
        misfit=[Misfit(**r) for r in diag.misfit],
        cost=Cost(baseline=diag.baseline_cost, extended=diag.extended_cost,
                  noise=diag.noise_cost),
        calibration=Calibration(**calibration),
        comparison=comparison,
        figures=figures,
        identified=identified,
    )
    result = to_json(validation)
    progress("Writing", 0, None, str(run_dir / "validation.json"))
    _write_validation(run_dir, result, numbers, traces, base_sims, ext_sims, classical)
    if write_plan is not None:
        write_extended_plan(run_dir / "plan.yaml", diag.plan, write_plan)
        result["extended_plan"] = str(write_plan)
    return result


def _check_filter(plan: Plan, run, numbers) -> None:
    """The errors' low-pass must lie below every recording's own Nyquist frequency (a 2 Hz
    filter on 1 Hz data filters nothing the recorder kept)."""
    cutoff = plan.validation.filter_hz
    for n in numbers:
        rate = (run.entry(n) or {}).get("recorded_rate_hz")
        if rate and not cutoff < rate / 2:
            raise ValidationError(
                f"{run.folder / 'plan.yaml'}: validation.filter_hz {cutoff:g} Hz is not below "
                f"the Nyquist frequency of test #{n}'s recording ({rate:.6g} Hz -> fs/2 = "
                f"{rate / 2:.6g} Hz); expected filter_hz < {rate / 2:.6g} Hz")


def _judgement(j) -> Judgement:
    return Judgement(transient_mae=j.transient_mae, steady_me=j.steady_me,
                     max_error=j.max_error, max_error_time_s=j.max_error_time_s,
                     initial_pu=j.initial_pu, within=j.within, failed=list(j.failed))


def _findings(diag: Diagnosis, evidence: dict, numbers) -> list[str]:
    """The signals beyond their tolerance, the causes with their parameters and evidence, the
    remainder and the verdict's sentence."""
    out = []
    beyond = [(j.max_error, n, s, j) for n in numbers
              for s, j in diag.baseline_judgement.get(n, {}).items() if not j.within]
    for _, n, s, j in sorted(beyond, key=lambda x: -x[0])[:3]:
        out.append(f"The plan's model is beyond its tolerance on {s} in Test #{n}: "
                   f"{'; '.join(j.failed)}.")
    for name, values in diag.causes.items():
        uncertainty = diag.uncertainty.get(name, {})
        estimate = diag.estimates.get(name, values)
        params = ", ".join(f"{k} = {estimate.get(k, v):.4g} +/- "
                           f"{uncertainty.get(k, float('nan')):.2g}"
                           + (f" ({v:.4g} in the extended model)"
                              if abs(estimate.get(k, v) - v) > 1e-3 * max(abs(v), 1e-9)
                              else "")
                           for k, v in values.items())
        kept = [t for t in diag.trials if t.name == name and t.kept]
        support = ""
        if kept:
            t = kept[-1]
            support = (f" It removes {100 * t.excess_share:.0f} % of the misfit beyond the "
                       f"noise (BIC {t.delta_bic:+.0f}")
            support += (f"; better on {t.cv_wins} of {t.cv_tests} tests left out in turn)."
                        if t.cv_tests else ").")
        out.append(f"Cause: {name} ({params}). {evidence[name]}{support}")
    if diag.causes and diag.remainder:
        where = ", ".join(f"{r['signal']} in Test #{r['test']}" for r in diag.remainder[:4])
        out.append(f"A remainder that no hypothesis of the library explains: {where} "
                   f"({len(diag.remainder)} test signal(s) beyond the tolerance with the "
                   "causes found).")
    if diag.verdict == "adequate":
        out.append("The plan's model is within its tolerance on every test and signal, and no "
                   "hypothesis clears the bar: the plan's model is adequate for these tests.")
    elif diag.verdict == "unexplained":
        out.append("The plan's model is beyond its tolerance, and no hypothesis of the library "
                   "explains it: the cause is not named.")
    if diag.misfit:
        out.append(_misfit_sentence(diag))
    return out


def _misfit_sentence(diag: Diagnosis) -> str:
    """Where the final model's misfit is real (beyond the noise), and how far beyond the noise
    and within or beyond the tolerance."""
    rows = diag.misfit
    shown = "; ".join(
        f"{r['signal']} in Test #{r['test']} ({r['noise_ratio']:.1f} times its noise, "
        f"{100 * r['tolerance_share']:.0f} % of its tolerance on "
        f"{FIGURE_WORDS.get(r['figure'], r['figure'])})"
        for r in rows[:4])
    more = f" and {len(rows) - 4} other test signal(s)" if len(rows) > 4 else ""
    what = "the extended model" if diag.causes else "the plan's model"
    why = ("no further cause is significant" if diag.causes
           else "no cause is significant, distinguishable from a modelling convention and "
                "material at once")
    return (f"A misfit beyond the noise that {what} leaves and that {why}: {shown}{more}.")


def _write_validation(run_dir: Path, result: dict, numbers, traces, base, ext,
                      classical) -> None:
    """Write ``validation.json`` and its overlays; an earlier validation is kept numbered,
    the manifest records the new one's checksum and marks the reports made before stale.

    ``result['replaced']`` says what was kept aside, ``result['stale_reports']`` which
    reports no longer show the folder's results.
    """
    remove_stale_partials(run_dir)
    tmp_dir = partial_name(run_dir / "validation")
    tmp_json = partial_name(run_dir / VALIDATION)
    try:
        tmp_dir.mkdir()
        _write_overlays(tmp_dir, numbers, traces, base, ext, classical)
        result["replaced"] = None
        reports = read_json(run_dir / "manifest.json").get("reports") or []
        result["stale_reports"] = [  # the new validation.json differs from what they show
            f"{r.get('pdf')} (made {r.get('created', '?')}) does not show this validation; "
            "render it again" for r in reports]
        tmp_json.write_text(dumps(result))
        result["replaced"] = keep_earlier_validation(run_dir)
        if result["replaced"] is not None:  # the file says what it replaced
            tmp_json.write_text(dumps(result))
        os.replace(tmp_dir, run_dir / "validation")
        os.replace(tmp_json, run_dir / VALIDATION)
    except OSError as exc:
        raise ValidationError(f"{run_dir}: cannot write the validation "
                              f"({exc.strerror or exc})") from None
    finally:
        shutil.rmtree(tmp_dir, ignore_errors=True)
        tmp_json.unlink(missing_ok=True)
    sha = sha256_file(run_dir / VALIDATION)
    update_manifest(run_dir, lambda m: m.update(
        validation={"file": VALIDATION, "sha256": sha, "created": result["created"],
                    "tests": numbers}))
    mark_stale_reports(run_dir)


def _write_overlays(folder: Path, numbers, traces, base, ext, classical) -> None:
    for n in numbers:
        data = {"time_s": traces[n].time_s}
        for label, src in (("measured", traces[n].signals), ("plan", base[n].signals),
                           ("extended", ext[n].signals), ("classical", classical[n].signals)):
            for sig in OVERLAY_SIGNALS:
                if sig in src and sig in traces[n].signals:
                    data[f"{sig}_{label}_pu"] = src[sig]
        write_columns_csv(folder / f"{n}.csv", data)


def write_extended_plan(original: Path, extended: Plan, out: str | Path) -> None:
    """Write the plan with the fitted extensions, keeping every other value of the original."""
    out = Path(out)
    data = yaml.safe_load(Path(original).read_text())
    new = extended.model_dump(mode="json", exclude_none=True)
    for section in ("extensions", "unit", "servo", "governor", "grid"):
        if section in new:
            merged = dict(data.get(section) or {})
            merged.update({k: v for k, v in new[section].items()
                           if k in (data.get(section) or {}) or _differs(extended, section, k)})
            if section == "unit" and "water_starting_time_s" in new["unit"] and \
                    extended.unit.conduits is None:
                merged.pop("conduits", None)
            if merged or section in data:  # a plan without a grid section keeps none
                data[section] = merged
    text = ("# Written by campaign validate: the plan with the fitted model extensions.\n"
            + yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    from ..plan import parse_plan

    parse_plan(text, source=str(out))  # the written plan must load
    tmp = out.with_name(f".{out.name}.partial-{os.getpid()}")
    tmp.write_text(text)
    tmp.replace(out)


def _differs(plan: Plan, section: str, key: str) -> bool:
    from ..plan import schema

    default_model = {"extensions": schema.Extensions, "grid": schema.Grid}.get(section)
    if default_model is None:
        return True
    return getattr(getattr(plan, section), key) != default_model.model_fields[key].default
