"""What a test procedure declares, in one place: see :class:`Procedure`.

A procedure is one kind of disturbance of the methodology's tests (a frequency step, a sweep,
a load step...). Its file declares the plan's section for it (a pydantic model), what it
drives (:data:`DRIVES`), how the simulator's waveform takes it (a kind code of
:func:`campaign.simulator.disturbances.disturbance_pu` and its parameters), the recorded
signal that replays it on the model (:class:`Replay`), the analysis families that apply to
it, whether the hypotheses read it as a step, and its words and figures.

Nothing here imports numpy or numba: the plan reads the procedures when it loads.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..signals import BY_NAME


@dataclass(frozen=True)
class Drive:
    """What a disturbance drives on the bench.

    Attributes
    ----------
    name : str
        ``'frequency'``, ``'gate'`` or ``'load'`` (a ``file`` disturbance's ``target``).
    words : str
        What it drives, in words.
    injected : str
        The signal that carries the disturbance: where a recording's disturbance instant is
        found (:func:`campaign.bench.channels.injected_signal`).
    mode : str
        The test's mode it needs (``open_loop``, ``closed_loop``).
    kernel_mode : int
        The simulator loop's mode: 0 frequency injected into the governor, 1 gate control
        (the servomotor follows a set point, the governor's loop open), 2 closed loop on the
        island with the load disturbed.
    figures : tuple of str
        The report's figures of a test that drives it (names of
        :func:`campaign.report.chapters.test_figures.figures_of_test`), unless its procedure
        names its own.
    pss_figures : tuple of str
        The figures added when the test has the PSS emulation on.
    """

    name: str
    words: str
    injected: str
    mode: str
    kernel_mode: int
    figures: tuple[str, ...]
    pss_figures: tuple[str, ...] = ()


DRIVES: dict[str, Drive] = {d.name: d for d in (
    Drive("frequency", "injected frequency", "freq_dev", "open_loop", 0,
          ("injected", "pid_gate", "power")),
    Drive("gate", "gate set point", "gate", "open_loop", 1, ("gate_power",)),
    Drive("load", "island load", "Sim_pelec", "closed_loop", 2,
          ("freq", "gate", "power_estimate", "overlay_freq", "overlay_gate", "overlay_power"),
          pss_figures=("pss_power", "pss_freq")),
)}
"""What a disturbance can drive, by name."""


@dataclass(frozen=True)
class Replay:
    """How a bench test is replayed on the model (:func:`campaign.validation.replay_test`).

    ``signal`` is the recorded signal whose change from its initial level drives the model
    (what the test's disturbance drives); with ``stroke`` it is the stroke itself, prescribed
    to the water and the turbine (the servomotor bypassed: a gate-control ramp's set point is
    not recorded).
    """

    signal: str
    stroke: bool = False


REPLAY_FREQUENCY = Replay("freq_dev")
REPLAY_LOAD = Replay("Sim_pelec")
REPLAY_STROKE = Replay("gate", stroke=True)

FAMILIES = ("step", "droop", "sweep", "sinus")
"""The analysis families a procedure may name (besides ``any``, every test's, and
``closed_loop``, every closed-loop test's; see :func:`campaign.procedures.families`)."""


@dataclass(frozen=True)
class Procedure:
    """One kind of disturbance, declared once.

    Attributes
    ----------
    kind : str
        The plan's ``disturbance.kind``.
    schema : type
        Its section of the plan (a pydantic model whose ``kind`` is ``Literal[kind]``).
    words : str
        A short noun phrase for tables (``'frequency step'``).
    label : str
        A few characters for the terminal's tables (``'freq. step'``).
    panel : str
        Its name on the bench's controller panel, in open loop (``'Step'``, ``'Sweep'``).
    drives : str or callable
        What it drives, a key of :data:`DRIVES`; or ``drives(disturbance)`` when the
        disturbance says (a file's ``target``).
    code : int or None
        Its kind code in the simulator's waveform
        (:data:`campaign.simulator.disturbances.KIND_CODES`); None when its samples come with
        the simulation (a file).
    pack : callable or None
        ``pack(disturbance)``: the waveform's parameters (see
        :func:`campaign.simulator.disturbances.disturbance_pu`), a list of floats.
    replay : Replay or callable
        The recorded signal that replays it; or ``replay(disturbance)``.
    families : tuple of str
        The analysis families (of :data:`FAMILIES`) that apply to it.
    step_evidence : bool
        Whether the hypotheses read its step figures as evidence
        (:func:`campaign.validation.hypotheses.base.step_like`). The analysis' step family
        applies where ``'step'`` is in :attr:`families`: the two differ for a file, whose
        shape is the file's (analysed as a step, not taken as a step's evidence).
    amplitude : callable
        ``amplitude(disturbance)``: its size in a few characters (``'-0.005 pu'``).
    describe : callable
        ``describe(disturbance, unit)``: the disturbance in words, with its amplitude and unit
        (``unit`` is the plan's ``unit`` section).
    figures : tuple of str or None
        The report's figures of its tests; None: those of what it drives
        (:attr:`Drive.figures`).
    """

    kind: str
    schema: type
    words: str
    label: str
    panel: str
    drives: str | Callable
    code: int | None
    pack: Callable | None
    replay: Replay | Callable
    families: tuple[str, ...]
    step_evidence: bool
    amplitude: Callable
    describe: Callable
    figures: tuple[str, ...] | None = None

    def __post_init__(self):
        fixed = [self.drives] if isinstance(self.drives, str) else []
        bad = [f for f in self.families if f not in FAMILIES]
        if bad or any(d not in DRIVES for d in fixed) or (self.code is None) != (self.pack is None):
            raise ValueError(f"procedure {self.kind}: unknown families {bad}, drives "
                             f"{self.drives!r}, or a code without its packing")

    def drive(self, disturbance) -> Drive:
        """What a disturbance of this kind drives."""
        name = self.drives if isinstance(self.drives, str) else self.drives(disturbance)
        return DRIVES[name]

    @property
    def mode(self) -> str | None:
        """The test's mode it needs; None when the disturbance says (a file's target)."""
        return DRIVES[self.drives].mode if isinstance(self.drives, str) else None

    def replayed_by(self, disturbance) -> Replay:
        """The recorded signal that replays a disturbance of this kind."""
        return self.replay if isinstance(self.replay, Replay) else self.replay(disturbance)


for _d in DRIVES.values():
    if _d.injected not in BY_NAME:
        raise ImportError(f"campaign.procedures: drive {_d.name}: unknown signal {_d.injected}")
