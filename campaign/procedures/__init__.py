"""The test procedures: one file per kind of disturbance, each declaring it once.

Each file (:mod:`.frequency_step`, :mod:`.frequency_ramp`, :mod:`.frequency_sweep`,
:mod:`.sinus`, :mod:`.gate_ramp`, :mod:`.load_step`, :mod:`.file`, :mod:`.playback`) declares a
:class:`~.base.Procedure`: its section of the plan, what it drives, its waveform's kind code
and parameters, the recorded signal that replays it, the analysis families that apply, whether
the hypotheses read it as a step, and its words and figures. :mod:`.registry` lists them and
derives what the plan, the simulator, the bench import, the analysis, the validation and the
report read; every name is importable from here.

The procedures' sections are the plan's: they are built on :mod:`campaign.plan.schema.base`,
and the plan's schema takes them from :mod:`.registry` and the procedure files (never from
this package's namespace), so that whichever is imported first, the plan is complete before
any procedure is declared.
"""

from ..plan.schema import base as _plan_base  # noqa: F401  (the plan first: see above)
from .base import DRIVES, FAMILIES, Drive, Procedure, Replay
from .registry import (
    BY_KIND,
    CLOSED_LOOP_KINDS,
    OPEN_LOOP_KINDS,
    PROCEDURES,
    STEP_KINDS,
    describe,
    drive,
    families,
    figure_kinds,
    procedure,
)

__all__ = ["Procedure", "Drive", "Replay", "DRIVES", "FAMILIES", "PROCEDURES", "BY_KIND",
           "OPEN_LOOP_KINDS", "CLOSED_LOOP_KINDS", "STEP_KINDS", "procedure", "drive",
           "families", "figure_kinds", "describe"]
