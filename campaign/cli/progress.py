"""The library's progress callback (:mod:`campaign.progress`) drawn as one line on stderr."""

from __future__ import annotations

import time

from rich.progress import BarColumn, Progress, ProgressColumn
from rich.text import Text

from .output import err_console


class _StageColumn(ProgressColumn):
    """The stage and its item in a column of fixed width, cut with an ellipsis."""

    def __init__(self, width: int):
        super().__init__()
        self.width = width

    def render(self, task) -> Text:
        text = Text(task.fields.get("stage", ""), style="bold")
        item = task.fields.get("item", "")
        if item:
            text.append("  ")
            text.append(item)
        text.truncate(self.width, overflow="ellipsis", pad=True)
        return text


class _CountColumn(ProgressColumn):
    """``k/N`` for a stage with a count, blank for one without."""

    WIDTH = 9

    def render(self, task) -> Text:
        if task.total is None:
            return Text(" " * self.WIDTH)
        return Text(f"{task.completed:.0f}/{task.total:.0f}".rjust(self.WIDTH),
                    style="progress.download")


class _ClockColumn(ProgressColumn):
    """The time since the command started: it runs through every stage."""

    WIDTH = 7

    def __init__(self):
        super().__init__()
        self.start = time.monotonic()

    def render(self, task) -> Text:
        s = int(time.monotonic() - self.start)
        return Text(f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}", style="progress.elapsed")


class ProgressLine:
    """The library's progress callback (:mod:`campaign.progress`) drawn as one line on
    stderr: the stage and its item, a bar (pulsing for a stage without a count), ``k/N`` and
    the time since the command started. Nothing is drawn when stderr is not a terminal.

    Use it as a context manager; ``first_stage`` is shown until the library's first call.
    """

    def __init__(self, first_stage: str = "Loading campaign"):
        width = err_console.width
        bar = max(8, min(24, width // 4))
        gaps = 3  # one space between the four columns
        stage = max(10, width - 1 - bar - _CountColumn.WIDTH - _ClockColumn.WIDTH - gaps)
        self.first_stage = first_stage
        self.progress = Progress(
            _StageColumn(stage), BarColumn(bar_width=bar), _CountColumn(), _ClockColumn(),
            console=err_console, transient=True, disable=not err_console.is_terminal,
            refresh_per_second=8,
        )
        self.task = None
        self.key = None

    def __enter__(self) -> ProgressLine:
        self.progress.start()
        self(self.first_stage, 0, None)
        return self

    def __exit__(self, *exc) -> bool:
        self.progress.stop()
        return False

    def __call__(self, stage: str, done: int, total: int | None, item: str = "") -> None:
        item = " ".join(str(item).split())
        if (stage, total) != self.key:  # a new stage: a new task, its bar from the start
            if self.task is not None:
                self.progress.remove_task(self.task)
            self.task = self.progress.add_task("", total=total, completed=done, stage=stage,
                                               item=item)
            self.key = (stage, total)
        else:
            self.progress.update(self.task, completed=done, item=item)
