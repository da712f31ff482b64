"""Per-unit bases: the campaign's and each program's, converted explicitly.

The methodology puts every power on the rated turbine power (95 MW in the example);
:mod:`campaign.export.kernel` and the fit work on it. The programs differ:

* **PSS/E** puts a governor's powers on the machine's MVA base (``MBASE`` of the generator
  record; HYGOV and WPIDHY have no turbine rating of their own). Each power parameter
  (:data:`~campaign.export.models.TURBINE`: At, Dturb, PMAX, PMIN, D, P1-P3) is multiplied
  by ``rated_turbine_power_mw / rated_mva`` and a droop on the power (REG) by its inverse.
  Gate, flow, speed and times are not powers and do not change (HYGOV's R is a speed per
  unit gate).
* **PSLF** puts them on ``mwcap`` when it is given: the record carries ``mwcap`` = the rated
  turbine power, and the values stay on the turbine base (not confirmed against the PSLF
  manual: the ``mwcap`` convention as GE's model library describes it for hygov).
* **CIM** (IEC 61970-302) puts them on the class's ``mwbase`` [MW]: written as the rated
  turbine power, the values stay on the turbine base.
"""

from __future__ import annotations

import numpy as np

from .models import PER_TURBINE, TURBINE, StandardModel

PROGRAMS = ("psse", "pslf", "cim")


def factor(unit, base: str, program: str) -> float:
    """What a campaign value with per-unit ``base`` is multiplied by in ``program``."""
    if program != "psse":
        return 1.0
    k = unit.rated_turbine_power_mw / unit.rated_mva
    return {TURBINE: k, PER_TURBINE: 1.0 / k}.get(base, 1.0)


def base_words(unit, base: str, program: str) -> str:
    """The per-unit base of a parameter in a program, in words."""
    pt, mva = unit.rated_turbine_power_mw, unit.rated_mva
    if base == TURBINE:
        return (f"machine base {mva:g} MVA" if program == "psse"
                else f"turbine {pt:g} MW ({'mwcap' if program == 'pslf' else 'mwbase'})")
    if base == PER_TURBINE:
        return (f"speed pu per pu of {mva:g} MVA" if program == "psse"
                else f"speed pu per pu of {pt:g} MW")
    return {"gate": "gate stroke 0-100 %", "s": "-", "flow": "flow at full gate, head 1",
            "frequency": "rated frequency", "-": "-"}.get(base, base)


def to_program(model: StandardModel, values, unit, program: str) -> dict[str, float]:
    """The model's values (campaign bases) on ``program``'s bases, by PSS/E name."""
    return {p.name: float(v) * factor(unit, p.base, program)
            for p, v in zip(model.params, values, strict=True)}


def from_program(model: StandardModel, values: dict, unit, program: str) -> np.ndarray:
    """Back from ``program``'s bases to the campaign's (the model's order)."""
    return np.array([float(values[p.name]) / factor(unit, p.base, program)
                     for p in model.params])
