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


def compiled(function: Callable) -> Callable:
    """Mark ``function`` as called by the compiled loop; return it unchanged.

    It must keep to what numba's nopython mode compiles: floats, ints, booleans, numpy
    arrays and the ``math`` and ``numpy`` functions numba supports.
    """
    MARKED.append(function)
    return function
