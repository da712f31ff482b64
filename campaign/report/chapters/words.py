"""The words every chapter uses: the signals', the test kinds', the axes' and the
disturbances' (the planning printout uses :func:`disturbance_text` too)."""

from __future__ import annotations

FREQ_LABEL = "Frequency deviation [pu]"
STROKE_LABEL = "Stroke [pu]"
POWER_LABEL = "Power [pu]"
SIGNAL_TEXT = {
    "freq_dev": "frequency deviation", "pid_out": "PID output", "gate": "gate stroke",
    "TU_pelec": "TU_pelec (electric)", "TU_pmec": "TU_pmec (mechanical)",
    "Sim_pmec": "Sim_pmec (mechanical, island)", "Sim_pelec": "Sim_pelec (load)",
    "head": "net head", "flow": "flow", "pss_dv": "PSS voltage", "pmec": "mechanical power",
}
KIND_TEXT = {
    "frequency_step": "frequency step", "frequency_ramp": "frequency ramp",
    "frequency_sweep": "frequency sweep", "sinus": "frequency sinus",
    "gate_ramp": "gate-control ramp", "load_step": "load step", "file": "signal from a file",
}


def disturbance_text(test, plan) -> str:
    """The disturbance in words, with its amplitude and unit."""
    d = test.disturbance
    u = plan.unit
    if d.kind == "frequency_step":
        sign = "Negative" if d.amplitude_pu < 0 else "Positive"
        return (f"{sign} frequency step of {d.amplitude_pu:+g} pu "
                f"({d.amplitude_pu * u.rated_frequency_hz * 1000:+.0f} mHz)")
    if d.kind == "frequency_ramp":
        return (f"Frequency ramp of {d.rate_pu_per_s:+g} pu/s for {d.ramp_duration_s:g} s "
                f"(to {d.rate_pu_per_s * d.ramp_duration_s:+g} pu), then held")
    if d.kind == "frequency_sweep":
        return (f"Frequency sweep ({d.law}) from {d.start_hz:g} Hz to {d.end_hz:g} Hz over "
                f"{d.sweep_duration_s:g} s, crest amplitude {d.crest_pu:g} pu")
    if d.kind == "sinus":
        tail = f" for {d.sinus_duration_s:g} s" if d.sinus_duration_s else ""
        return f"{d.frequency_hz:g} Hz frequency sinus, crest amplitude {d.crest_pu:g} pu{tail}"
    if d.kind == "gate_ramp":
        return (f"Gate-control ramp of {d.rate_pu_per_s:+g} pu/s for {d.ramp_duration_s:g} s "
                f"({d.rate_pu_per_s * d.ramp_duration_s:+g} pu), without the feedback's "
                "correction")
    if d.kind == "load_step":
        return (f"Load step of {d.amplitude_pu:+g} pu "
                f"({d.amplitude_pu * u.rated_turbine_power_mw:+.2f} MW)")
    return f"Signal {d.value_column!r} of {d.path} driving the {d.target}"
