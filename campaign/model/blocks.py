"""Nonlinear and dynamic building blocks, each a small pure function (compiled into the simulator's loop).

Stateful blocks take their previous state and return the new one, so that the simulator's
loop owns every state and each block can be tested alone.
"""

from __future__ import annotations

import math

from .jit import compiled


@compiled
def saturation(x, lower, upper):
    """Clip ``x`` to ``[lower, upper]``."""
    if x < lower:
        return lower
    if x > upper:
        return upper
    return x


@compiled
def dead_band(x, half_width):
    """Dead band without jump: 0 inside ``+/-half_width``, ``x -/+ half_width`` outside.

    The governor's intentional frequency dead band [pu frequency].
    """
    if x > half_width:
        return x - half_width
    if x < -half_width:
        return x + half_width
    return 0.0


@compiled
def backlash(x_in, y_prev, width):
    """Backlash (lost motion) of total ``width``: the output moves only when pushed.

    .. math:: y = \\min(\\max(y_{prev}, x - w/2), x + w/2)
    """
    half = 0.5 * width
    lo = x_in - half
    hi = x_in + half
    if y_prev < lo:
        return lo
    if y_prev > hi:
        return hi
    return y_prev


@compiled
def rate_limit(target, y_prev, rise_per_s, fall_per_s, dt_s):
    """Move ``y_prev`` towards ``target`` by at most ``rise_per_s dt`` up, ``fall_per_s dt`` down."""
    step = target - y_prev
    up = rise_per_s * dt_s
    down = fall_per_s * dt_s
    if step > up:
        return y_prev + up
    if step < -down:
        return y_prev - down
    return target


@compiled
def lag_gain(dt_s, time_constant_s):
    """Exact update gain of a first-order lag over one step, ``1 - exp(-dt/T)`` (1 if T = 0)."""
    if time_constant_s <= 0.0:
        return 1.0
    return 1.0 - math.exp(-dt_s / time_constant_s)


@compiled
def lag_step(y_prev, u, gain):
    """First-order lag 1/(1 + T s) over one step with the gain of :func:`lag_gain`.

    Exact for an input held over the step; a gain of 1 returns ``u`` itself.
    """
    if gain >= 1.0:
        return u
    return y_prev + gain * (u - y_prev)


@compiled
def delay_line(buffer, write_index, value, delay_steps):
    """Pure time delay of ``delay_steps`` steps (fractional: linear interpolation).

    Parameters
    ----------
    buffer : ndarray
        Ring buffer, longer than ``delay_steps + 1``, filled with the initial value.
    write_index : int
        Where ``value`` is written this step.
    value : float
        The present input.
    delay_steps : float
        Dead time over the step [steps]; 0 returns ``value``.

    Returns
    -------
    float
        The input ``delay_steps`` steps ago.
    """
    return delay_ring(buffer, 0, buffer.shape[0], write_index, value, delay_steps)


@compiled
def delay_ring(array, first, length, write_index, value, delay_steps):
    """:func:`delay_line` on the ring buffer ``array[first:first + length]``, in place.

    The simulator's loop keeps a ring inside an extension's state array this way, without
    taking a view of it at every step.
    """
    array[first + write_index] = value
    if delay_steps <= 0.0:
        return value
    whole = int(delay_steps)
    frac = delay_steps - whole
    i0 = write_index - whole
    if i0 < 0:
        i0 += length
    i1 = i0 - 1
    if i1 < 0:
        i1 += length
    return (1.0 - frac) * array[first + i0] + frac * array[first + i1]


@compiled
def indexed_delay(state, value, delay_steps):
    """:func:`delay_ring` on ``state`` = [write index, ring buffer...], advancing the index.

    The state of a pure delay in the simulator's loop (a servomotor's or a measurement's dead
    time): one array, the write index kept in its first entry.
    """
    n = state.shape[0] - 1
    widx = int(state[0])
    y = delay_ring(state, 1, n, widx, value, delay_steps)
    widx += 1
    if widx == n:
        widx = 0
    state[0] = widx
    return y
