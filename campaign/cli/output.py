"""What every command prints with: the consoles, one-line messages, tables fitted to the
terminal's width, per cents and plurals, JSON."""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

import typer
from rich import box
from rich.cells import cell_len
from rich.console import Console
from rich.table import Table
from rich.text import Text

console = Console()
err_console = Console(stderr=True)


def _say(*parts) -> None:
    """One line on stderr, never wrapped, never read as markup."""
    err_console.print(Text.assemble(*parts), soft_wrap=True, highlight=False)


# ----------------------------------------------------------------- tables


@dataclass
class Col:
    """A column of a terminal table.

    Cells that do not wrap (identifiers, numbers) are always shown whole; cells that wrap
    (titles, free text) wrap at spaces and are never narrower than their longest word (up
    to ``cap`` characters; a longer word is cut with an ellipsis, never broken across
    lines). When the terminal is too narrow, the columns of highest ``drop`` go first
    (0: never dropped).
    """

    header: str
    cells: list
    justify: str = "left"
    wrap: bool = False
    drop: int = 0
    cap: int | None = 24
    style: str | None = None

    def texts(self) -> list[Text]:
        return [c if isinstance(c, Text) else Text(str(c)) for c in self.cells]

    def widths(self) -> tuple[int, int]:
        """(least, natural) width of the column's content."""
        plains = [self.header] + [t.plain for t in self.texts()]
        natural = max([cell_len(line) for p in plains for line in p.split("\n")] + [1])
        if not self.wrap:
            return natural, natural
        word = max([cell_len(w) for p in plains for w in p.split()] + [1])
        least = word if self.cap is None else min(word, self.cap)
        return min(least, natural), natural


def _chrome(n: int) -> int:
    """Width the table's separators and padding take (box.SIMPLE_HEAD, no edge)."""
    return 3 * n - 3


def fit_table(title: str | None, layouts: list[list[Col]], width: int) -> Table:
    """A table for a terminal ``width`` wide: the first of ``layouts`` that fits whole, or
    the last with columns dropped (highest ``drop`` first) until it fits."""
    cols = layouts[-1]
    for candidate in layouts:
        if sum(c.widths()[0] for c in candidate) + _chrome(len(candidate)) <= width:
            cols = candidate
            break
    else:
        cols = list(cols)
        while sum(c.widths()[0] for c in cols) + _chrome(len(cols)) > width:
            droppable = [c for c in cols if c.drop]
            if not droppable:
                break
            cols.remove(max(droppable, key=lambda c: c.drop))
    sizes = [c.widths() for c in cols]
    widths = [least for least, _ in sizes]
    room = width - _chrome(len(cols)) - sum(widths)
    while room > 0:  # the room left goes to the wrapping columns that can use it
        short = [(natural - w, i) for i, ((_, natural), w, c) in
                 enumerate(zip(sizes, widths, cols, strict=True)) if c.wrap and natural > w]
        if not short:
            break
        widths[max(short)[1]] += 1
        room -= 1
    table = Table(title=Text(title, style="italic") if title else None, box=box.SIMPLE_HEAD,
                  show_edge=False, pad_edge=False, header_style="bold")
    for c, w in zip(cols, widths, strict=True):
        table.add_column(Text(c.header), justify=c.justify, width=w, no_wrap=not c.wrap,
                         overflow="ellipsis", style=c.style)
    columns = [c.texts() for c in cols]
    for row in zip(*columns, strict=True):
        table.add_row(*row)
    return table


def percent(fraction: float, digits: int = 2, signed: bool = False) -> str:
    """A fraction in per cent, rounded; a value that rounds to zero is 0, never -0."""
    value = round(100 * fraction, digits) + 0.0
    if value == 0:
        value = 0.0
    return f"{value:{'+' if signed and value else ''}.{digits}f} %"


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def _print(out: Console, *parts) -> None:
    out.print(Text.assemble(*parts), highlight=False)


def _bullets(out: Console, marker: Text, lines: list[str]) -> None:
    """Lines of prose after a marker, wrapped at spaces under their first word."""
    if not lines:
        return
    grid = Table.grid(padding=(0, 1))
    grid.add_column(no_wrap=True)
    grid.add_column()
    for line in lines:
        grid.add_row(marker, Text(line))
    out.print(grid)

def _report_json(result) -> dict:
    return {k: str(v) if isinstance(v, Path) else v
            for k, v in dataclasses.asdict(result).items()}


def _emit_json(data) -> None:
    typer.echo(json.dumps(data, indent=1))
