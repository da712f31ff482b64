"""The model validation chapter, when the run folder has a ``validation.json`` (``campaign
validate``): the verdict and findings, the causes found with their parameters, the NRMSE of
the plan's and the extended model, each test's signals against the plan's tolerance and the
remainder, the tests' figures measured and simulated, the hypotheses tried and why each was
kept or not, the calibration, and the overlays of each test (measured, plan's model, extended
model, classical model) like Figures 18-20.
"""

from __future__ import annotations

from ...analysis.records import Figures
from ...validation.records import Calibration
from ...validation.tolerance import FIGURE_WORDS
from ...validation.trial import criteria
from ..formatting import fmt_fixed, fmt_value
from .figure_list import FigureList
from .validation_figures import validation_figures
from .words import SIGNAL_TEXT


def _measured_droop(f: Figures):
    return f.droop.measured_droop_pu if f.droop is not None else None


SIDE_BY_SIDE = (
    ("gate dead time [s]", lambda f: f.of("step", "gate", "dead_time_s")),
    ("gate delay after the PID output [s]", lambda f: f.gate_delay_after_pid_s),
    ("TU_pelec steady change [pu]", lambda f: f.of("step", "TU_pelec", "change")),
    ("water hammer depth [pu]", lambda f: f.of("water_hammer", "TU_pelec", "depth_pu")),
    ("largest gate speed [pu/s]", lambda f: f.gate_max_rate_pu_per_s),
    ("measured droop [pu]", _measured_droop),
    ("lowest frequency deviation [pu]", lambda f: f.freq_min_pu),
    ("power resonance [Hz]", lambda f: f.resonance_hz),
    ("sinus gain of the gate [pu/pu]", lambda f: f.of("sinus", "gate", "gain")),
    ("sinus phase of TU_pelec [deg]", lambda f: f.of("sinus", "TU_pelec", "phase_deg")),
)
"""The tests' figures compared measured and simulated: (label, the figure of a test's
:class:`~campaign.analysis.records.Figures`)."""


def validation_chapter(run, figures: FigureList, curves) -> dict | None:
    """The chapter's tables and figures (``validation`` in the templates), None when the run
    has no validation; its figures are added to ``figures``. ``curves`` (a
    :class:`~.model_curves.ModelCurves`) holds the run's validation, typed, and reads the
    overlays."""
    v = curves.validation
    if v is None:
        return None
    fmt = fmt_value
    causes = []
    for c in v.causes:
        params = [(k, fmt(c.estimate.get(k, val)), fmt(c.uncertainty.get(k)), fmt(val))
                  for k, val in c.parameters.items()]
        causes.append({"name": c.name, "params": params, "evidence": c.evidence})
    kept = {c.name for c in v.causes}
    correlations = [(pair, fmt_fixed(r, 2)) for t in v.ranking if t.kept and t.name in kept
                    for pair, r in t.correlation.items()]
    nrmse = []  # the NRMSE of the changes (validation.json's change_nrmse)
    for n, sigs in v.change_nrmse.items():
        for sig, e in sigs.items():
            nrmse.append((f"#{n}", SIGNAL_TEXT.get(sig, sig), fmt_fixed(100 * e.baseline, 2),
                          fmt_fixed(100 * e.extended, 2),
                          fmt_fixed(100 * (e.baseline - e.extended), 2)))
    ranking = [ranking_row(r) for r in v.ranking]
    judged = []  # each test's signal against the tolerance, plan's model and extended model
    for n, sigs in v.judgement.items():
        for sig, j in sigs.items():
            b, e = j.baseline, j.extended
            judged.append((f"#{n}", SIGNAL_TEXT.get(sig, sig), _pct(b.transient_mae),
                           _pct(b.steady_me), _pct(b.max_error),
                           "within" if b.within else "beyond",
                           _pct(e.transient_mae) if v.causes else "",
                           ("within" if e.within else "beyond") if v.causes else ""))
    remainder = [(f"#{r.test}", SIGNAL_TEXT.get(r.signal, r.signal), "; ".join(r.failed),
                  fmt_fixed(r.max_error_time_s, 1)) for r in v.remainder]
    tol = v.tolerance.get("tolerance", {})
    side = []
    for n, figs in v.figures.items():
        for label, get in SIDE_BY_SIDE:
            a, b = get(figs.measured), get(figs.baseline)
            if a is None and b is None:
                continue
            side.append((f"#{n}", label, fmt(a), fmt(b)))
    cal = v.calibration or Calibration()
    guessed = {name for name in cal.guesses.values() if name}
    calibration = [(k, "guess" if k in guessed else "setting", fmt(cal.plan.get(k)), fmt(val),
                    fmt(cal.uncertainty.get(k)))
                   for k, val in cal.fitted.items()]
    uncalibrated = sorted(g for g, name in cal.guesses.items() if not name)
    return {
        "verdict": v.verdict,
        "findings": v.findings,
        "warnings": v.warnings,
        "tests": v.tests,
        "causes": causes,
        "correlations": correlations,
        "nrmse": nrmse,
        "nrmse_definition": v.change_nrmse_definition,
        "ranking": ranking,
        "judged": judged,
        "remainder": remainder,
        "tolerance": {k: _pct(tol.get(k)) for k in ("transient_mae", "steady_me", "max_error")}
        | {"initial_pu": fmt(tol.get("initial_pu")),
           "filter_hz": fmt(v.tolerance.get("filter_hz")),
           "own": sorted(v.tolerance.get("signals", {}))},
        "calibration": calibration,
        "uncalibrated_guesses": uncalibrated,
        "identified": [(f"{x.words} [{x.unit}]",
                        fmt(x.value) + (f" ± {x.std:.2g}" if x.std == x.std and x.std else ""),
                        fmt(x.plan), fmt(x.extended),
                        x.basis + (f". {x.note[0].upper()}{x.note[1:]}" if x.note else ""))
                       for x in v.identified],
        "criteria": criteria(),
        "misfit": [(f"#{r.test}", SIGNAL_TEXT.get(r.signal, r.signal),
                    fmt_fixed(r.noise_ratio, 1), _pct(r.tolerance_share),
                    FIGURE_WORDS.get(r.figure, r.figure))
                   for r in v.misfit],
        "side_by_side": side,
        "figures": validation_figures(run, figures, curves),
    }


def ranking_row(r) -> tuple:
    """A hypothesis tried, as the ranking table shows it: round, name, ΔBIC, share of the
    misfit removed [%], cross-validation (a dash when it was not run), kept or why not, and
    its parameters: fitted, or, for a hypothesis the screening stopped (no ΔBIC), the best
    point of its grid."""
    params = ", ".join(f"{k} = {fmt_value(x)}" for k, x in r.parameters.items())
    if r.delta_bic is None and params:
        params = f"not fitted; the grid's best point: {params}"
    wins, _, total = r.cross_validation.partition("/")
    return (str(r.round), r.name, fmt_fixed(r.delta_bic, 0),
            fmt_fixed(100 * r.residual_share_removed, 0),
            r.cross_validation if total not in ("", "0") else "–",
            "yes" if r.kept else "; ".join(r.reasons), params)


def _pct(x) -> str:
    """A share as a percentage with sensible figures; blank when there is none."""
    if x is None or x != x:
        return ""
    return fmt_fixed(100 * x, 1 if abs(x) >= 0.01 else 2)
