"""What operating records identify, measured the same way on the records and on the models.

A unit in service is no designed test: no step, no sweep, no island. Its records still show
some of the plant plainly, and :func:`identify` measures each on the recording and, by the
same function on the same samples, on the replays of the plan's model and of the extended
model (:mod:`campaign.analysis.operating` holds the functions):

* the conduits' head loss at rated flow, from the steady net head against the flow;
* the waterway's free oscillation (the surge tank's mass oscillation) after the stroke's
  last movement: its period and damping ratio;
* the droop a unit on the grid shows in its ambient frequency response, where the frequency
  moves enough to tell it (the correlation of the power with the frequency);
* the turbine's flow at the ramps' strokes, against the model's.

Each figure carries its uncertainty and what it was computed on; a figure the records do not
support is left out with the reason in :attr:`Identified.note` (a record that never reaches a
steady state, an oscillation that does not stand above the noise).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis import operating as op

STEADY_WINDOW_S = 60.0
"""The least length of a steady stretch [s] (longer than the governor's and the water's
dynamics, shorter than an event's plateau)."""
STEADY_FLOW_M3S_PER_RATED = 0.5 / 37.0
STEADY_HEAD_M_PER_RATED = 1.0 / 371.0
"""A stretch is steady where the flow stays within 1.4 % of the rated flow and the net head
within 0.27 % of the rated head (0.5 m3/s and 1 m on a 37 m3/s, 371 m unit)."""
SETTLE_S = (30.0, 60.0)
"""How long after the stroke's last movement the free oscillation is taken from [s]: past
the closing's water hammer (the first that gives a fit, with three modes or one)."""
MIN_CORRELATION = 0.5
"""The ambient droop is given only where the power's correlation with the frequency is at
least this (otherwise the frequency barely moves, or the set point does)."""


@dataclass(frozen=True)
class Identified:
    """One figure the records identify: measured, and on the plan's and the extended model.

    ``value``/``std`` are the record's, ``plan``/``extended`` the same function on each
    model's replay (None when the model gives no such figure), in ``unit``.
    """

    name: str
    words: str
    unit: str
    value: float
    std: float
    plan: float | None
    extended: float | None
    basis: str
    note: str = ""


def _on_models(sims: dict, figure) -> dict:
    """``figure(replays by test)`` on each model (key -> value), None where the model's replay
    gives no such figure (the function raises ``ValueError``)."""
    out = {}
    for key, by_test in sims.items():
        try:
            out[key] = figure(by_test)
        except ValueError:
            out[key] = None
    return out


def _steady_points(plan, traces: dict, sims: dict | None, numbers):
    u = plan.unit
    q_m, h_m, q_s, h_s, where = [], [], [], [], []
    for n in numbers:
        s = traces[n].signals
        if "flow" not in s or "head" not in s:
            continue
        t = np.asarray(traces[n].time_s)
        q = np.asarray(s["flow"]) * u.rated_flow_m3s
        h = np.asarray(s["head"]) * u.rated_net_head_m
        windows = op.steady_windows(
            t, q, h, window_s=STEADY_WINDOW_S,
            tolerance=(STEADY_FLOW_M3S_PER_RATED * u.rated_flow_m3s,
                       STEADY_HEAD_M_PER_RATED * u.rated_net_head_m))
        if not windows:
            continue
        m = op.window_mask(t, windows)
        q_m.append(q[m])
        h_m.append(h[m])
        if sims is not None:
            q_s.append(np.asarray(sims[n].signals["flow"])[m] * u.rated_flow_m3s)
            h_s.append(np.asarray(sims[n].signals["head"])[m] * u.rated_net_head_m)
        where.append(f"#{n} " + ", ".join(f"{a:.0f}-{b:.0f} s" for a, b in windows))
    def cat(parts):
        return np.concatenate(parts) if parts else np.array([])

    return cat(q_m), cat(h_m), cat(q_s), cat(h_s), where


def _head_loss(plan, traces, sims: dict, numbers) -> Identified | None:
    u = plan.unit
    q, h, _, _, where = _steady_points(plan, traces, None, numbers)
    if q.size < 3 or float(np.ptp(q)) < 0.2 * u.rated_flow_m3s:
        return None
    fit = op.head_loss_coefficient(q, h)
    def loss_m(by_test):
        _, _, qs, hs, _ = _steady_points(plan, traces, by_test, numbers)
        return float(op.head_loss_coefficient(qs, hs).loss_at(u.rated_flow_m3s))

    models = _on_models(sims, loss_m)
    return Identified(
        "head_loss_at_rated_flow_m", "head loss at rated flow (steady net head against flow)",
        "m", float(fit.loss_at(u.rated_flow_m3s)), float(fit.loss_std_at(u.rated_flow_m3s)),
        models.get("plan"), models.get("extended"),
        f"H = H0 - k Q^2 on {fit.n_points} steady samples (about {fit.n_effective:.0f} "
        f"independent; {'; '.join(where)}): H0 = {fit.static_head_m:.2f} m, k = "
        f"{fit.loss_coefficient:.3g} m/(m3/s)^2")


def free_oscillation_after_stroke(t, head_m, gate, modes=(3, 1)):
    """The net head's free oscillation after the stroke's last movement (by more than 1 %),
    on about 1 s samples: ``(FreeOscillation, from when [s])``
    (:func:`campaign.analysis.operating.free_oscillation` with each count of ``modes`` in
    turn: three beside the tail water's slower ones, or one alone (a model's); from the first
    of :data:`SETTLE_S` after the movement that gives a fit).

    Raises
    ------
    ValueError
        If no oscillation stands out in the stretch.
    """
    step = max(1, int(round(1.0 / float(t[1] - t[0]))))
    t, head_m, gate = t[::step], head_m[::step], gate[::step]
    moved = np.nonzero(np.abs(gate - gate[-1]) > 0.01)[0]
    still = t[moved[-1]] if moved.size else t[0]
    last = None
    for settle in SETTLE_S:
        free = t >= still + settle
        for n_modes in modes:
            try:
                return op.free_oscillation(t[free], head_m[free], n_modes=n_modes), still + settle
            except ValueError as exc:
                last = exc
    raise last


def _oscillation(plan, traces, sims: dict, numbers) -> list[Identified]:
    u = plan.unit
    out = []
    for n in numbers:
        s = traces[n].signals
        if "head" not in s or "gate" not in s:
            continue
        t = np.asarray(traces[n].time_s)
        try:
            osc, from_s = free_oscillation_after_stroke(
                t, np.asarray(s["head"]) * u.rated_net_head_m, np.asarray(s["gate"]))
        except ValueError:
            continue
        mode = osc.modes[0]
        def mode_of(by_test, n=n, t=t, gate=np.asarray(s["gate"])):
            head_m = np.asarray(by_test[n].signals["head"]) * u.rated_net_head_m
            return free_oscillation_after_stroke(t, head_m, gate)[0].modes[0]

        models = _on_models(sims, mode_of)
        basis = (f"Test #{n} from {from_s:.0f} s: the strongest of {len(osc.modes)} damped "
                 f"modes of the net head ({', '.join(f'{x.period_s:.0f} s' for x in osc.modes)})")
        for name, words, unit, attr, std in (
                ("free_oscillation_period_s", "period of the waterway's free oscillation", "s",
                 "period_s", "period_std_s"),
                ("free_oscillation_damping_ratio", "its damping ratio", "-", "damping_ratio",
                 "damping_ratio_std")):
            out.append(Identified(
                name, words, unit, float(getattr(mode, attr)), float(getattr(mode, std)),
                *(None if models.get(k) is None else float(getattr(models[k], attr))
                  for k in ("plan", "extended")), basis))
    return out


def _droop(plan, traces, sims: dict, numbers) -> list[Identified]:
    out = []
    for n in numbers:
        test, s = plan.test(n), traces[n].signals
        if test.disturbance.kind != "playback" or test.disturbance.target != "frequency" or \
                "TU_pelec" not in s or "freq_dev" not in s:
            continue
        t = np.asarray(traces[n].time_s)
        try:
            d = op.droop_from_ambient(t, s["freq_dev"], s["TU_pelec"], detrend=True)
        except ValueError as exc:
            out.append(Identified("ambient_droop_pu", "droop in the ambient frequency response",
                                  "pu", float("nan"), float("nan"), None, None, f"Test #{n}",
                                  note=f"not identified: {exc}"))
            continue
        def droop_of(by_test, n=n, t=t, f=s["freq_dev"]):
            power = by_test[n].signals["TU_pelec"]
            return float(op.droop_from_ambient(t, f, power, detrend=True).droop_pu)

        models = _on_models(sims, droop_of)
        note = "" if abs(d.correlation) >= MIN_CORRELATION else (
            f"not identified: the power's correlation with the frequency is {d.correlation:.2f} "
            f"(at least {MIN_CORRELATION:g} needed; the frequency's spread is "
            f"{1e3 * d.frequency_std_pu * plan.unit.rated_frequency_hz:.0f} mHz)")
        out.append(Identified("ambient_droop_pu", "droop in the ambient frequency response",
                              "pu", float(d.droop_pu), float(d.droop_std_pu), models.get("plan"),
                              models.get("extended"),
                              f"Test #{n}: {d.averaging_s:.0f} s means, r = {d.correlation:.2f}",
                              note))
    return out


def _ramp_flow(plan, traces, sims: dict, numbers) -> list[Identified]:
    u = plan.unit
    out = []
    for n in numbers:
        s = traces[n].signals
        if not {"gate", "flow", "TU_pelec"} <= set(s) or float(np.ptp(s["gate"])) < 0.3:
            continue
        try:
            rec = op.characteristic_from_ramp(s["gate"], s["flow"], s["TU_pelec"])
        except ValueError:
            continue
        top = int(np.argmax(rec.stroke_pu))
        def flow_m3s(by_test, n=n, s=s, rec=rec, top=top):
            m = op.characteristic_from_ramp(s["gate"], by_test[n].signals["flow"],
                                            by_test[n].signals["TU_pelec"])
            return float(np.interp(rec.stroke_pu[top], m.stroke_pu, m.flow_pu)
                         * u.rated_flow_m3s)

        models = _on_models(sims, flow_m3s)
        out.append(Identified(
            "ramp_flow_at_largest_stroke_m3s",
            f"flow at the ramp's largest stroke ({100 * rec.stroke_pu[top]:.0f} %)", "m3/s",
            float(rec.flow_pu[top] * u.rated_flow_m3s),
            float(rec.flow_spread_pu[top] * u.rated_flow_m3s), models.get("plan"),
            models.get("extended"),
            f"Test #{n}: binned means over the stroke of {rec.n_points} samples (quasi-static "
            "where the ramp is slow against the water)"))
    return out


def identify(plan, traces: dict, sims: dict, numbers) -> list[Identified]:
    """Every figure of the module the records support (see there), in its order.

    ``sims`` maps a model's key (``'plan'``, ``'extended'``) to its replays by test.
    """
    out = []
    loss = _head_loss(plan, traces, sims, numbers)
    if loss is not None:
        out.append(loss)
    out += _oscillation(plan, traces, sims, numbers)
    out += _ramp_flow(plan, traces, sims, numbers)
    out += _droop(plan, traces, sims, numbers)
    return out
