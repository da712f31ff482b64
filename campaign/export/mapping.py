"""From the plan's model to a standard model: what maps one to one, what is fitted, what is
lost.

:func:`start_values` gives the one-to-one values (the fit's start); :data:`MAPPING` is the
table the report and the terminal print; :func:`limitations` says, test by test, what of the
validated model a standard model cannot represent (why a test may fail).

===========================  ==========================  ==============================  =========
plan (validated model)       HYGOV                       WPIDHY                          kind
===========================  ==========================  ==============================  =========
Tw (Equation 1)              TW                          TW                              one to one, then fitted
permanent droop              R (on the desired gate)     REG (on the electric power)     one to one, then fitted
power transducer lag         -                           TREG                            one to one, then fitted
PID kp, ki                   r = 1/kp, Tr = kp/ki        KD ~ kp, KP ~ ki (gate speed)   fitted
PID kd, derivative filter    lost (PI only)              KI, TA (no counterpart)         fitted / lost
frequency transducer         Tf                          -                               fitted
valve gain, valve lag        Tg ~ 1/kv                   TB, TA                          fitted
opening, closing rates       VELM = the smaller          VELMX, VELMN                    one to one (HYGOV: one rate)
position limits              GMAX, GMIN                  GATMX, GATMN                    one to one
characteristic (Eq. 8-10)    At, qNL                     P1, P2, P3 at G1, G2, 1         from the characteristic, fitted
head loss, gross head        lost (head 1, no friction)  lost                            lost
servo dead time, backlash    lost (fitted lags absorb)   lost                            lost
frequency dead band          lost (HYGOVDB not written)  lost                            lost
elastic column, surge tank   lost (rigid column)         lost                            lost
a12, ab22                    Dturb = 0                   D = 0                           lost
===========================  ==========================  ==============================  =========
"""

from __future__ import annotations

import numpy as np

from ..model.turbine import characteristics_from_plan
from ..plan.schema import Plan
from .models import HYGOV, WPIDHY, StandardModel
from .simulate import ExportError

MAPPING = (
    ("Tw (Equation 1)", "TW", "TW", "one to one, then fitted"),
    ("permanent droop", "R (on the desired gate)", "REG (on the electric power)",
     "one to one, then fitted"),
    ("power transducer lag", "-", "TREG", "one to one, then fitted"),
    ("PID kp, ki", "r = 1/kp, Tr = kp/ki", "KD ~ kp, KP ~ ki (gate speed)", "fitted"),
    ("PID kd, derivative filter", "lost (PI only)", "KI, TA (no counterpart)", "fitted / lost"),
    ("frequency transducer", "Tf", "-", "fitted"),
    ("valve gain, valve lag", "Tg ~ 1/kv", "TB, TA", "fitted"),
    ("opening, closing rates", "VELM = the smaller", "VELMX, VELMN",
     "one to one (HYGOV: one rate)"),
    ("position limits", "GMAX, GMIN", "GATMX, GATMN", "one to one"),
    ("characteristic (Eq. 8-10)", "At, qNL", "P1, P2, P3 at G1, G2, 1",
     "from the characteristic, fitted"),
    ("head loss, gross head", "lost (head 1, no friction)", "lost", "lost"),
    ("servo dead time, backlash", "lost (fitted lags absorb)", "lost", "lost"),
    ("frequency dead band", "lost (HYGOVDB not written)", "lost", "lost"),
    ("elastic column, surge tank", "lost (rigid column)", "lost", "lost"),
    ("a12, ab22", "Dturb = 0", "D = 0", "lost"),
)
"""The mapping table (plan, HYGOV, WPIDHY, kind), as in the module's docstring."""


def _strokes(plan: Plan, tests) -> list[float]:
    from ..model.steady_state import initial_conditions

    ch = characteristics_from_plan(plan.unit)
    out = []
    for n in tests:
        try:
            _, st = initial_conditions(plan, plan.test(n), ch, plan.simulation.turbine_model)
            out.append(float(st.stroke_pu))
        except Exception:  # noqa: BLE001 - a test the plan cannot start: no stroke to use
            continue
    return out or [0.75]


def start_values(model: StandardModel, plan: Plan, tests) -> np.ndarray:
    """The standard model's one-to-one values from the plan (see module), on the campaign's
    bases, within the model's bounds."""
    u, gov, sv = plan.unit, plan.governor, plan.servo
    ch = characteristics_from_plan(u)
    velm_open, velm_close = sv.opening_rate_pu_per_s, sv.closing_rate_pu_per_s
    if model is HYGOV:
        qnl = ch.no_load_flow_pu()
        at = float(ch.power_at_rated_head_pu(1.0)) / (1.0 - qnl)
        values = {
            "R": gov.permanent_droop_pu,
            "r": 1.0 / gov.kp if gov.kp > 0 else 1.0,
            "Tr": gov.kp / gov.ki_per_s if gov.ki_per_s > 0 else 10.0,
            "Tf": max(gov.frequency_transducer_s, 0.02),
            "Tg": 1.0 / sv.valve_gain_per_s + sv.valve_time_constant_s,
            "VELM": min(velm_open, velm_close),
            "GMAX": min(sv.position_max_pu, gov.output_max_pu),
            "GMIN": max(sv.position_min_pu, gov.output_min_pu),
            "TW": u.tw_s,
            "At": at,
            "Dturb": 0.0,
            "qNL": qnl,
        }
    elif model is WPIDHY:
        strokes = _strokes(plan, tests)
        g2 = float(np.clip(round(min(strokes) - 0.05, 2), 0.2, 0.9))
        g1 = round(0.5 * g2, 2)
        p = [float(ch.power_at_rated_head_pu(x)) for x in (g1, g2, 1.0)]
        g0 = float(np.median(strokes))
        slope = (float(ch.power_at_rated_head_pu(min(g0 + 0.02, 1.0)))
                 - float(ch.power_at_rated_head_pu(g0 - 0.02))) / (min(g0 + 0.02, 1.0) - g0 + 0.02)
        droop = gov.permanent_droop_pu
        if (gov.feedback) != "power":  # a gate droop, as a droop on the power near g0
            droop = droop / max(slope, 0.1)
        values = {
            "TREG": gov.power_transducer_s,
            "REG": droop,
            "KP": gov.ki_per_s,
            "KI": 0.01,
            "KD": gov.kp,
            "TA": 0.05,
            "TB": max(sv.valve_time_constant_s, 0.01),
            "VELMX": velm_open,
            "VELMN": -velm_close,
            "GATMX": min(sv.position_max_pu, gov.output_max_pu),
            "GATMN": max(sv.position_min_pu, gov.output_min_pu),
            "TW": u.tw_s,
            "PMAX": round(1.2 * max(p[2], 1.0), 2),
            "PMIN": 0.0,
            "D": 0.0,
            "G0": 0.0,
            "G1": g1,
            "P1": p[0],
            "G2": g2,
            "P2": p[1],
            "P3": p[2],
        }
    else:  # pragma: no cover - MODELS lists the two
        raise KeyError(model.name)
    for q in model.params:  # a value the fit does not move must be one the model can take
        if q.name not in model.fitted and not q.lower <= values[q.name] <= q.upper:
            raise ExportError(
                f"{model.name}: {q.name} = {values[q.name]:.4g} {q.unit} from the plan is "
                f"outside {model.name}'s range {q.lower:g} to {q.upper:g} ({q.description}): "
                "limits that cannot be met")
    return np.array([float(np.clip(values[q.name], q.lower, q.upper)) for q in model.params])


def _slope(f, x: float, h: float = 0.01) -> float:
    return (float(f(x + h)) - float(f(x - h))) / (2.0 * h)


def limitations(model: StandardModel, plan: Plan, validated: Plan, tests,
                values=None) -> dict:
    """What the validated model has that the standard model lacks, by test (``0``: every
    test): sentences an engineer reads as why a test fails. With the fitted ``values``, also
    where the standard model's gate-to-power slope differs from the validated model's
    characteristic at a test's stroke by more than 10 %."""
    out: dict[int, list[str]] = {0: []}
    if values is not None:
        from ..model.hydraulics import head_loss_coefficient_pu
        from ..model.steady_state import _steady, initial_conditions
        from .kernel import gate_to_power_pu

        ch = characteristics_from_plan(validated.unit)
        for n in tests:
            try:
                _, st = initial_conditions(validated, validated.test(n), ch,
                                           validated.simulation.turbine_model)
            except Exception:  # noqa: BLE001 - no stroke, no slope to compare
                continue
            g = float(st.stroke_pu)
            u = validated.unit
            phi = head_loss_coefficient_pu(u.head_loss_at_rated_flow_m, u.rated_net_head_m)
            theirs = _slope(lambda x, hg=st.gross_head_pu, phi=phi, u=u: _steady(
                ch, x, hg, phi, head_exponent=u.power_head_exponent)[3], g)
            if model is HYGOV:
                mine = float(values[model.index("At")])
            else:
                mine = _slope(lambda x: gate_to_power_pu(x, np.asarray(values, float)), g)
            if theirs > 0 and abs(mine / theirs - 1.0) > 0.10:
                out.setdefault(n, []).append(
                    f"the characteristic reduced to {'At, qNL' if model is HYGOV else 'three segments'}: "
                    f"{model.name}'s power rises {mine:.2f} pu per pu gate at test #{n}'s "
                    f"stroke {g:.2f}, the validated model's {theirs:.2f} (at its head, with the head loss)")
    ext, gov = validated.extensions, validated.governor
    common = out[0]
    if ext.servo_dead_time_s > 0:
        common.append(f"{model.name} has no dead time (the validated model's servomotor has "
                      f"{ext.servo_dead_time_s:.3g} s)")
    if ext.backlash_pu > 0:
        common.append(f"{model.name} has no backlash ({100 * ext.backlash_pu:.2g} % of the "
                      "stroke in the validated model)")
    if gov.dead_band_pu > 0:
        common.append(f"{model.name} as written has no frequency dead band "
                      f"({gov.dead_band_pu:.2g} pu in the validated model)")
    if ext.elastic_water_column is not None:
        common.append(f"{model.name}'s water column is rigid (the validated model's is elastic)")
    if ext.surge_tank is not None:
        common.append(f"{model.name} has no surge tank")
    if model is HYGOV and gov.kd_s > 0:
        common.append(f"HYGOV's governor is a PI: the plan's derivative (kd = {gov.kd_s:g} s) "
                      "is lost")
    if model is HYGOV and abs(validated.servo.opening_rate_pu_per_s
                              - validated.servo.closing_rate_pu_per_s) > 1e-9:
        common.append("HYGOV has one velocity limit VELM for opening and closing")
    heads = {}
    for n in tests:
        test = validated.test(n)
        fb = test.feedback or gov.feedback
        mine = "gate" if model is HYGOV else "power"
        if fb != mine and not (model is HYGOV and fb == "pid_output"):
            out.setdefault(n, []).append(
                f"test #{n} ran with {fb.replace('_', ' ')} feedback; {model.name}'s droop "
                f"acts on the {'desired gate' if model is HYGOV else 'electric power'}")
        heads[n] = test.operating_point.gross_head_m or validated.unit.gross_head_m
    if heads:
        usual = float(np.median(list(heads.values())))
        for n, h in heads.items():
            if h is not None and abs(h - usual) > 0.02 * usual:
                out.setdefault(n, []).append(
                    f"test #{n} ran at {h:g} m gross head against {usual:g} m in most tests; "
                    f"{model.name}'s turbine has one head (its gain does not follow it)")
    return out
