"""How long work tells its caller how far it has got: one callback, the same everywhere.

Every long call of the library (:func:`campaign.runner.run_plan`,
:func:`campaign.validation.validate.validate_run`, :func:`campaign.validation.diagnose.diagnose`,
:func:`campaign.report.render_report`, :func:`campaign.report.demo.run_demo`) takes a
``progress`` callable::

    progress(stage, done, total, item="")

stage : str
    The step under way, a short human label: ``"Simulating"``, ``"Figures"``, ``"Layout"``.
done : int
    How many items of the stage are finished: 0 at the stage's first call, ``total`` at its
    last (a stage without a count is only ever called with 0).
total : int or None
    How many items the stage has, known before its first call and the same in all its calls;
    ``None`` for a stage without a count (weasyprint's layout, a calibration): the caller shows
    that the work goes on without a fraction.
item : str
    What the latest call is about (a test, a figure's caption, a hypothesis), or "".

A stage begins with its ``done=0`` call and lasts until the next stage begins or the library
call returns; stages do not nest. The calls come from the caller's thread. The library draws
nothing: the command line turns the calls into a progress bar, a test into a list.
"""

from __future__ import annotations

from typing import Protocol


class Progress(Protocol):
    """The progress callback (see the module's documentation)."""

    def __call__(self, stage: str, done: int, total: int | None, item: str = "") -> None: ...


def no_progress(stage: str, done: int, total: int | None, item: str = "") -> None:
    """The callback used when the caller gives none: reports nothing."""


def prefixed(progress: Progress | None, prefix: str) -> Progress:
    """A callback that passes every call on to ``progress`` with ``prefix`` before the stage
    (a composite call such as the demo tells which of its parts is under way)."""
    progress = progress or no_progress

    def tell(stage: str, done: int, total: int | None, item: str = "") -> None:
        progress(f"{prefix}{stage}", done, total, item)

    return tell
