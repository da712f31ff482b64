"""The model's functions that the simulator's compiled loop calls.

The model stays plain Python: the plan loads and the tests call each function without
numba. :func:`compiled` marks a function the loop calls; :mod:`campaign.simulator.kernel`
registers every marked function with numba (``register_jitable``) before it compiles the
loop, so that the loop runs the very source that the tests of ``campaign.model`` check.
"""

from __future__ import annotations

from collections.abc import Callable

MARKED: list[Callable] = []
"""Every function marked with :func:`compiled`, in the order of marking."""


def compiled(function: Callable | None = None, *, inline: bool = False):
    """Mark ``function`` as called by the compiled loop; return it unchanged.

    It must keep to what numba's nopython mode compiles: floats, ints, booleans, numpy
    arrays and the ``math`` and ``numpy`` functions numba supports.

    ``@compiled(inline=True)``: the generated loop holds the function's body in place of a
    statement that calls it (:mod:`campaign.simulator.inline`), for a function with a loop
    of its own that LLVM would otherwise keep as a call. Its only ``return`` is then its last
    statement.
    """
    def mark(f: Callable) -> Callable:
        MARKED.append(f)
        f._campaign_inline = inline
        return f

    return mark if function is None else mark(function)


def is_inline(function: Callable) -> bool:
    """Whether ``function`` is marked ``@compiled(inline=True)``."""
    return getattr(function, "_campaign_inline", False) is True
