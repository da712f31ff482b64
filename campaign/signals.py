"""The bench's signals, in one table: name, per-unit base, engineering unit, words, column.

Every signal the simulator computes and the bench records has one row of :data:`TABLE`, in
the order the simulator's loop writes them (:data:`campaign.simulator.kernel.OUT` is
:data:`NAMES`). Everything else is derived from it: the plan's signal names
(:data:`campaign.plan.SIGNALS`), the units a recording may give each signal
(:func:`recorded_units`), the per-unit bases of a run's manifest (:func:`per_unit_bases`), a
trace's columns (:func:`column`, ``<name>_pu``) and the words of tables and figures.

Per unit is a unit, with one base per quantity (:data:`BASES`): power on the rated turbine
power, frequency on the rated frequency, head on the rated net head, flow on the rated flow,
the stroke 0 pu closed and 1 pu open. This module imports nothing heavy, so that the plan can
read it when it loads.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Base:
    """A per-unit base: what 1 pu of a quantity is.

    Attributes
    ----------
    name : str
        The quantity (``'power'``), the key of :data:`BASES` and of the manifest's bases.
    rated : str or None
        The plan's key under ``unit`` that 1 pu is (``'rated_turbine_power_mw'``); None when
        the base is not one key (the stroke's two calibration points, the terminal voltage).
    unit : str or None
        The engineering unit of ``rated`` (``'MW'``).
    words : str
        The base in words (``'rated turbine power'``).
    recorded_in : tuple of str
        The units a recording may give a signal on this base (converted to per unit by
        :func:`campaign.bench.to_pu`), in the order messages list them.
    reference : str or None
        The signal the base is defined on, listed first among those on the base (the stroke
        is the gate's; the PID output shares it).
    also : tuple of str
        What else than signals is on this base (listed in the manifest after them).
    """

    name: str
    rated: str | None
    unit: str | None
    words: str
    recorded_in: tuple[str, ...] = ()
    reference: str | None = None
    also: tuple[str, ...] = ()


@dataclass(frozen=True)
class Signal:
    """One signal of the bench and of the simulator.

    Attributes
    ----------
    name : str
        Its bench name (``'TU_pelec'``), as the plan, the traces and the analysis call it.
    base : str
        Its per-unit base, a key of :data:`BASES`.
    unit : str
        Its engineering unit (``'MW'``, ``'Hz'``, ``'% stroke'``), 1 pu being the base's
        rated value (100 % for the stroke).
    words : str
        What tables call it (``'TU_pelec (electric)'``).
    axis : str
        The label of a figure's axis that shows it in per unit.
    meaning : str
        One sentence of what it is.
    """

    name: str
    base: str
    unit: str
    words: str
    axis: str
    meaning: str

    @property
    def column(self) -> str:
        """Its column in a trace file: ``<name>_pu``."""
        return column(self.name)

    def per_pu(self, unit) -> float:
        """How many of its engineering unit 1 pu is, for a plan's ``unit`` section
        (``rated_turbine_power_mw`` MW, 100 % stroke...)."""
        if self.unit == "% stroke":
            return 100.0
        b = BASES[self.base]
        if b.rated is None:
            return 1.0
        return getattr(unit, b.rated)


_FREQ = "Frequency deviation [pu]"
_STROKE = "Stroke [pu]"
_POWER = "Power [pu]"

BASES: dict[str, Base] = {b.name: b for b in (
    Base("power", "rated_turbine_power_mw", "MW", "rated turbine power", ("MW", "pu", "%"),
         also=("load steps", "droop")),
    Base("frequency", "rated_frequency_hz", "Hz", "rated frequency", ("pu", "Hz", "mHz", "%")),
    Base("head", "rated_net_head_m", "m", "rated net head", ("m", "bar", "pu", "%")),
    Base("flow", "rated_flow_m3s", "m3/s", "rated flow", ("m3/s", "pu", "%")),
    Base("stroke", None, "mm", "servomotor stroke, 0 pu at stroke_closed_mm and 1 pu at "
         "stroke_open_mm", ("mm", "%", "pu"), reference="gate"),
    Base("voltage", None, None, "rated terminal voltage", ("pu", "%")),
    Base("generator", "rated_mva", "MVA", "rated MVA",
         also=("inertia_constant_s", "xq_pu", "ra_pu", "grid.reactance_pu")),
)}
"""The per-unit bases, by quantity (the generator's applies to the plan's machine data, no
signal)."""

TABLE: tuple[Signal, ...] = (
    Signal("freq_dev", "frequency", "Hz", "frequency deviation", _FREQ,
           "Frequency deviation: the injected one in open loop, the island's in closed loop."),
    Signal("pid_out", "stroke", "% stroke", "PID output", _STROKE,
           "The governor's output, the servomotor's stroke command."),
    Signal("gate", "stroke", "% stroke", "gate stroke", _STROKE,
           "The servomotor's stroke (the gate's opening)."),
    Signal("TU_pelec", "power", "MW", "TU_pelec (electric)", _POWER,
           "The electric power as the bench measures it (first-order filter)."),
    Signal("TU_pmec", "power", "MW", "TU_pmec (mechanical)", _POWER,
           "The mechanical power the bench estimates from the electric power and the speed."),
    Signal("Sim_pmec", "power", "MW", "Sim_pmec (mechanical, island)", _POWER,
           "The island emulation's mechanical power (TU_pelec + dpm_dw x frequency "
           "deviation)."),
    Signal("Sim_pelec", "power", "MW", "Sim_pelec (load)", _POWER,
           "The island emulation's load, with its disturbance."),
    Signal("head", "head", "m", "net head", "Net head [pu]", "The turbine's net head."),
    Signal("flow", "flow", "m3/s", "flow", "Flow [pu]", "The turbine's flow."),
    Signal("pss_dv", "voltage", "pu", "PSS voltage", "Voltage deviation [pu]",
           "The terminal voltage's deviation the PSS emulation makes."),
    Signal("pmec", "power", "MW", "mechanical power", _POWER,
           "The turbine's mechanical power (the model's; no bench records it)."),
)
"""Every signal, in the order the simulator's loop writes them."""

NAMES: tuple[str, ...] = tuple(s.name for s in TABLE)
"""The signals' names, in the table's order."""

BY_NAME: dict[str, Signal] = {s.name: s for s in TABLE}

if len(BY_NAME) != len(TABLE) or any(s.base not in BASES for s in TABLE):
    raise ImportError("campaign.signals: a signal named twice, or on an unknown base")


def column(name: str) -> str:
    """A signal's column in a trace file: ``<name>_pu``."""
    return f"{name}_pu"


def name_of(column_name: str) -> str | None:
    """The signal of a trace file's column (``'gate_pu'`` -> ``'gate'``), None if it is not
    a per-unit column."""
    return column_name[:-3] if column_name.endswith("_pu") else None


def recorded_units(name: str) -> tuple[str, ...]:
    """The units a recording may give a signal in (its base's, see :attr:`Base.recorded_in`)."""
    return BASES[BY_NAME[name].base].recorded_in


def on_base(base: str) -> tuple[str, ...]:
    """The signals on a base, its reference first, then in the table's order."""
    names = [s.name for s in TABLE if s.base == base]
    ref = BASES[base].reference
    return tuple(sorted(names, key=lambda n: n != ref))


def per_unit_bases(plan) -> dict:
    """The per-unit bases of every signal of a run, for its manifest: per quantity its rated
    value and unit (the stroke's calibration points) and what is on it."""
    u = plan.unit
    out = {}
    for b in BASES.values():
        if b.name == "stroke":
            entry = {"closed_mm": u.stroke_closed_mm, "open_mm": u.stroke_open_mm}
        elif b.rated is None:
            entry = {"base": b.words}
        else:
            entry = {"base": getattr(u, b.rated), "unit": b.unit}
        entry["applies_to"] = [*on_base(b.name), *b.also]
        out[b.name] = entry
    return out
