"""Where each metric of the analysis can be computed: the tests' families and the signals.

Kept apart from :mod:`campaign.analysis.results` (and its SciPy) so that the plan can check
its anticipated results when it loads, at no cost: the families of a test are its procedure's
(:func:`families`, :func:`campaign.procedures.families`), which
:func:`~campaign.analysis.results.analyse_test` dispatches on, and :data:`METRIC_SCOPE` has one
entry per metric of :data:`~campaign.analysis.results.METRICS`, in the same order. The signals
named here are the table's (:mod:`campaign.signals`).
"""

from __future__ import annotations

from ..signals import BY_NAME


def _signals(*names: str) -> tuple[str, ...]:
    unknown = [n for n in names if n not in BY_NAME]
    if unknown:
        raise ImportError(f"campaign.analysis.scope: unknown signals {unknown}")
    return names


POWER_SIGNALS = _signals("TU_pelec", "TU_pmec", "pmec")
"""The powers whose water hammer is measured against the gate."""
STEP_SIGNALS = _signals("freq_dev", "pid_out", "gate", "TU_pelec", "TU_pmec", "pmec",
                        "Sim_pelec")
"""The signals whose step figures a step-family test gets (``results._step_family``)."""
RESPONSE_SIGNALS = _signals("pid_out", "gate", "TU_pelec", "TU_pmec")
"""The outputs whose sinus response is measured."""


def families(kind: str, mode: str) -> set[str]:
    """The families of figures :func:`~campaign.analysis.results.analyse_test` computes for a
    test's disturbance kind and mode (:func:`campaign.procedures.families`)."""
    # imported here: the plan's schema imports this module while it loads the procedures
    from ..procedures.registry import families as of_procedure

    return of_procedure(kind, mode)


METRIC_SCOPE: dict[str, tuple[str, tuple[str, ...] | None, bool]] = {
    "steady_state_change": ("step", STEP_SIGNALS, True),
    "initial_value": ("step", STEP_SIGNALS, True),
    "final_value": ("step", STEP_SIGNALS, True),
    "min_value": ("any", None, True),
    "max_value": ("any", None, True),
    "dead_time_s": ("step", STEP_SIGNALS, True),
    "rise_time_s": ("step", STEP_SIGNALS, True),
    "overshoot_pct": ("step", STEP_SIGNALS, True),
    "settling_time_s": ("step", STEP_SIGNALS, True),
    "peak_deviation": ("step", STEP_SIGNALS, True),
    "peak_deviation_time_s": ("step", STEP_SIGNALS, True),
    "immediate_jump": ("step", ("pid_out",), False),
    "rate_of_change": ("step", ("pid_out", "gate"), False),
    "water_hammer_depth": ("step", POWER_SIGNALS, True),
    "water_hammer_pct": ("step", POWER_SIGNALS, True),
    "water_hammer_duration_s": ("step", POWER_SIGNALS, True),
    "resonance_hz": ("sweep", ("TU_pelec",), False),
    "sweep_gain": ("sweep", RESPONSE_SIGNALS, True),
    "sweep_phase_deg": ("sweep", RESPONSE_SIGNALS, True),
    "sinus_gain": ("sinus", RESPONSE_SIGNALS, True),
    "sinus_phase_deg": ("sinus", RESPONSE_SIGNALS, True),
    "stable": ("closed_loop", ("freq_dev",), False),
    "droop_pu": ("droop", None, False),
    "stop_time_s": ("closed_loop", ("freq_dev",), False),
}
"""Metric -> (the family of :func:`families` a test needs, the signals it can be computed on
(None: any), whether it needs one). The plan checks its anticipated results against it when
it loads."""

AT_FREQUENCY = frozenset({"sweep_gain", "sweep_phase_deg"})
"""The metrics read at an anticipated result's ``frequency_hz`` (which they need)."""
