"""The words every chapter uses, from where they are declared once: the signals' and their
axes' from :mod:`campaign.signals`, the test kinds' and the disturbances' from
:mod:`campaign.procedures` (the planning printout uses :func:`disturbance_text` too)."""

from __future__ import annotations

from ...procedures import PROCEDURES, describe
from ...signals import BY_NAME, TABLE

FREQ_LABEL = BY_NAME["freq_dev"].axis
STROKE_LABEL = BY_NAME["gate"].axis
POWER_LABEL = BY_NAME["TU_pelec"].axis
SIGNAL_TEXT = {s.name: s.words for s in TABLE}
KIND_TEXT = {p.kind: p.words for p in PROCEDURES}


def disturbance_text(test, plan) -> str:
    """The disturbance in words, with its amplitude and unit."""
    return describe(test.disturbance, plan.unit)
