"""How a recorder turns the plant's signals into samples: its conventions, which no nameplate
states and every device chooses differently.

A :class:`Recorder` describes, for each recorded signal,

* the analogue filter before the converter (none, first or second order, its time constant);
* how the converter samples: the value at the sample instant (sample and hold) or the mean
  over the sample interval before it (an integrating converter: half a sample late);
* the channel's latency, in whole samples, against the recorder's time axis (a channel that
  goes through another card, a digital signal read from a bus a cycle late);
* the noise's colour (a share of it low-pass, as the noise of a transducer's electronics and
  of the water's turbulence is) and a slow drift of the channel's zero over the record.

The default recorder is the bench's first one: no filter, sample and hold, no latency, white
noise, no drift (:func:`tests.plant.bench.record_test` then draws exactly what it always drew).
Everything here is numpy and scipy, nothing of ``campaign``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.signal import lfilter

ANALOGUE = ("pid_out", "gate", "TU_pelec", "TU_pmec", "head")
"""The channels measured through an analogue input: the others (the injected frequency, the
bench's Sim_pmec and Sim_pelec, the PSS voltage) are the bench's own numbers, never filtered."""


@dataclass(frozen=True)
class Channel:
    """One channel's conventions: ``order`` 0, 1 or 2 of its analogue filter of time
    constant ``filter_s`` (a second order is two lags of half of it each), and its
    ``latency_samples``."""

    order: int = 0
    filter_s: float = 0.0
    latency_samples: int = 0


@dataclass(frozen=True)
class Recorder:
    """A recorder's conventions (see the module); ``channels`` by signal name."""

    channels: dict = field(default_factory=dict)
    averaging: bool = False
    noise_colour_s: float = 0.0  # time constant of the coloured share of the noise (0: white)
    coloured_share: float = 0.0  # share of the noise's variance that is coloured
    drift_frac: dict = field(default_factory=dict)  # signal -> drift over the record [of range]
    bits: dict = field(default_factory=dict)  # signal -> the converter's bits (the bench's if absent)

    @property
    def fine(self) -> bool:
        """Whether the plant's signals are needed at every step (a filter, an average)."""
        return self.averaging or any(c.order and c.filter_s > 0 for c in self.channels.values())

    def channel(self, signal: str) -> Channel:
        return self.channels.get(signal, Channel())


def lag(y: np.ndarray, tau_s: float, dt_s: float) -> np.ndarray:
    """A first-order lag of time constant ``tau_s`` on samples ``dt_s`` apart, exact for an
    input that is linear between samples, starting in its steady state."""
    if tau_s <= 0:
        return y
    a = math.exp(-dt_s / tau_s)
    # exact for a ramp between samples: y[k] = a y[k-1] + b0 u[k] + b1 u[k-1]
    r = tau_s / dt_s
    b0 = 1.0 - r * (1.0 - a)
    b1 = r * (1.0 - a) - a
    return lfilter([b0, b1], [1.0, -a], y - y[0]) + y[0]


def analogue_filter(y: np.ndarray, channel: Channel, dt_s: float) -> np.ndarray:
    """The channel's analogue filter on the plant's signal at its integration step."""
    if not channel.order or channel.filter_s <= 0:
        return y
    if channel.order == 1:
        return lag(y, channel.filter_s, dt_s)
    half = 0.5 * channel.filter_s
    return lag(lag(y, half, dt_s), half, dt_s)


def sample(y: np.ndarray, per_sample: int, averaging: bool) -> np.ndarray:
    """Every ``per_sample``-th value (sample and hold), or the mean of the ``per_sample``
    values up to each sample instant (an integrating converter; the first sample is the
    value itself)."""
    held = y[::per_sample]
    if not averaging or per_sample == 1:
        return held.copy()
    c = np.concatenate([[0.0], np.cumsum(y - y[0])])
    idx = np.arange(held.size) * per_sample
    lo = np.maximum(idx - per_sample + 1, 0)
    mean = (c[idx + 1] - c[lo]) / (idx + 1 - lo) + y[0]
    return mean


def delay_samples(y: np.ndarray, k: int) -> np.ndarray:
    """The channel ``k`` samples late (its first value held before)."""
    if k <= 0:
        return y
    return np.concatenate([np.full(k, y[0]), y[:-k]])


def acquire(signals: dict, per_sample: int, dt_s: float, recorder: Recorder) -> dict:
    """The plant's signals (at its step when ``per_sample`` > 1) as the recorder samples
    them, before its noise: filtered, sampled and delayed channel by channel."""
    out = {}
    for name, y in signals.items():
        ch = recorder.channel(name)
        y = np.asarray(y, dtype=float)
        if name in ANALOGUE:
            y = analogue_filter(y, ch, dt_s)
        y = sample(y, per_sample, recorder.averaging and name in ANALOGUE)
        out[name] = delay_samples(y, ch.latency_samples)
    return out


def coloured(rng: np.random.Generator, n: int, tau_samples: float) -> np.ndarray:
    """Unit-variance AR(1) noise of correlation time ``tau_samples``, in its stationary
    state from the first sample."""
    a = math.exp(-1.0 / tau_samples)
    w = rng.normal(0.0, math.sqrt(1.0 - a * a), n)
    w[0] = rng.normal()
    return lfilter([1.0], [1.0, -a], w)


def drift(n: int, total: float) -> np.ndarray:
    """A linear drift from 0 to ``total`` over ``n`` samples."""
    return np.linspace(0.0, total, n)
