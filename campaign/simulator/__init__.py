"""The unit simulator: governor, servomotor, conduits, turbine, generator, bench island, PSS."""

from .core import InitialConditions, SimulationResult, build_setup, initial_conditions, simulate

__all__ = ["simulate", "SimulationResult", "InitialConditions", "initial_conditions",
           "build_setup", "bases"]


def bases(plan) -> dict:
    """The per-unit bases of every signal of a run, for the manifest."""
    u = plan.unit
    return {
        "power": {"base": u.rated_turbine_power_mw, "unit": "MW",
                  "applies_to": ["TU_pelec", "TU_pmec", "Sim_pmec", "Sim_pelec", "pmec",
                                 "load steps", "droop"]},
        "frequency": {"base": u.rated_frequency_hz, "unit": "Hz", "applies_to": ["freq_dev"]},
        "head": {"base": u.rated_net_head_m, "unit": "m", "applies_to": ["head"]},
        "flow": {"base": u.rated_flow_m3s, "unit": "m3/s", "applies_to": ["flow"]},
        "stroke": {"closed_mm": u.stroke_closed_mm, "open_mm": u.stroke_open_mm,
                   "applies_to": ["gate", "pid_out"]},
        "voltage": {"base": "rated terminal voltage", "applies_to": ["pss_dv"]},
        "generator": {"base": u.rated_mva, "unit": "MVA",
                      "applies_to": ["inertia_constant_s", "xq_pu", "ra_pu", "grid.reactance_pu"]},
    }
