"""The registry of test procedures, one file each, and what is derived from it.

The plan's disturbance union, its open- and closed-loop kinds, the simulator's kind codes,
the analysis families of a test and the report's figures of a test all read
:data:`PROCEDURES`. A new kind of disturbance is one file and one line here (and its
waveform in :func:`campaign.simulator.disturbances.disturbance_pu` when it has one).
"""

from __future__ import annotations

from . import (
    file,
    frequency_ramp,
    frequency_step,
    frequency_sweep,
    gate_ramp,
    load_step,
    playback,
    sinus,
)
from .base import DRIVES, Drive, Procedure

PROCEDURES: tuple[Procedure, ...] = (
    frequency_step.PROCEDURE,
    frequency_ramp.PROCEDURE,
    frequency_sweep.PROCEDURE,
    sinus.PROCEDURE,
    gate_ramp.PROCEDURE,
    load_step.PROCEDURE,
    file.PROCEDURE,
    playback.PROCEDURE,
)
"""Every procedure, in the order the plan's reference and its messages list the kinds."""

BY_KIND: dict[str, Procedure] = {p.kind: p for p in PROCEDURES}

if len(BY_KIND) != len(PROCEDURES):
    raise ImportError("campaign.procedures: a kind declared twice")

OPEN_LOOP_KINDS = {p.kind for p in PROCEDURES if p.mode == "open_loop"}
"""Kinds that need an open-loop test (a file's mode follows its target)."""
CLOSED_LOOP_KINDS = {p.kind for p in PROCEDURES if p.mode == "closed_loop"}
"""Kinds that need a closed-loop test."""
STEP_KINDS = {p.kind for p in PROCEDURES if "step" in p.families}
"""Kinds the analysis' step family applies to (a level before and after)."""


def procedure(disturbance) -> Procedure:
    """The procedure of a plan's disturbance."""
    return BY_KIND[disturbance.kind]


def drive(disturbance) -> Drive:
    """What a plan's disturbance drives (see :data:`DRIVES`)."""
    return BY_KIND[disturbance.kind].drive(disturbance)


def families(kind: str, mode: str) -> set[str]:
    """The families of figures :func:`~campaign.analysis.results.analyse_test` computes for a
    test's disturbance kind and mode: ``any``, its procedure's, ``closed_loop`` in closed
    loop."""
    out = {"any", *BY_KIND[kind].families}
    if mode == "closed_loop":
        out.add("closed_loop")
    return out


def figure_kinds(test) -> list[str]:
    """The report's figures of a test, by name, before any is left out for a missing signal:
    its procedure's, else those of what it drives (with the PSS's when the test has it)."""
    p = procedure(test.disturbance)
    if p.figures is not None:
        return list(p.figures)
    d = p.drive(test.disturbance)
    return list(d.figures) + (list(d.pss_figures) if test.pss else [])


def describe(disturbance, unit) -> str:
    """A disturbance in words, with its amplitude and unit (``unit``: the plan's section)."""
    return procedure(disturbance).describe(disturbance, unit)


__all__ = ["PROCEDURES", "BY_KIND", "DRIVES", "OPEN_LOOP_KINDS", "CLOSED_LOOP_KINDS",
           "STEP_KINDS", "procedure", "drive", "families", "figure_kinds", "describe"]
