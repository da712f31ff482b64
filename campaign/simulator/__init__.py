"""The unit simulator: governor, servomotor, conduits, turbine, generator, bench island, PSS."""

from ..signals import per_unit_bases as bases
from .core import InitialConditions, SimulationResult, build_setup, initial_conditions, simulate

__all__ = ["simulate", "SimulationResult", "InitialConditions", "initial_conditions",
           "build_setup", "bases"]
