"""Least-squares fitting of model parameters over several bench tests at once.

The residual of a test and signal is the difference of the simulated and measured changes
from their pre-disturbance levels (so that transducer offsets, and the small initial
mismatch the methodology removes "to match the initial condition", do not count), over the
measured range, after the disturbance, decimated to 10 Hz, and weighted so that every
test-signal pair counts the same; and, per test, the difference of the stroke levels before
the disturbance (:data:`LEVEL`: the steady state is evidence too). The
parameters are fitted within their physical bounds with ``scipy.optimize.least_squares``;
their uncertainty comes from the Jacobian: the residual variance inflated by the residual's
correlation length (neighbouring samples of a model error are not independent), or the
sandwich estimate of the structured residual where that is larger (:func:`hac_covariance`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares

from ..analysis.step import levels
from ..errors import SimulationError
from ..plan.schema import Plan
from ..procedures import procedure
from .replay import replay

COMPARED = ("pid_out", "gate", "TU_pelec", "head", "flow")
"""Signals compared in every test where they are recorded (the net head where a pressure
transducer at the spiral case records it: the methodology's "net head values if available";
the flow where a flow meter does); in closed loop the simulated frequency too."""

DECIMATE_HZ = 10.0

LEVEL = "gate_initial"
"""The residual's entry of a test's stroke before the disturbance: for the measured initial
power, a turbine whose characteristic is not the plan's needs another stroke, which the
changes from the initial levels do not show (the methodology's steady-state monitoring)."""
LEVEL_SCALE_PU = 0.25
"""The stroke level's difference is normalised by this [pu]: a 1 % stroke difference counts
like a 4 % NRMSE of a signal (a turbine table off by a few per cent shows there first)."""
LEVEL_ACCURACY_PU = 0.002
"""What the stroke transducer's calibration leaves uncertain in the level [pu]."""


@dataclass
class Dataset:
    """The measured side of a fit: tests, their bench traces, and per-signal scales."""

    plan: Plan
    traces: dict
    tests: list[int]
    scale: dict = field(default_factory=dict)  # (test, signal) -> range [pu]
    noise: dict = field(default_factory=dict)  # (test, signal) -> noise std [pu]
    index: dict = field(default_factory=dict)  # test -> sample indices compared
    level: dict = field(default_factory=dict)  # (test, signal) -> measured pre-disturbance level
    pre: dict = field(default_factory=dict)  # test -> the pre-disturbance window's samples
    recorder_lag_s: dict = field(default_factory=dict)
    """Signal -> time constant of a recorder's filter the model's signal goes through before
    it is compared (a convention: :mod:`campaign.validation.conventions`) [s]."""
    drift_pu: float = 0.0
    """Compare each signal's changes with a linear drift of its zero removed, by up to this
    much over the record after the disturbance [pu of the signal] (a convention)."""

    @classmethod
    def build(cls, plan: Plan, traces: dict, tests=None) -> Dataset:
        tests = sorted(tests or traces)
        ds = cls(plan, traces, tests)
        for n in tests:
            tr = traces[n]
            test = plan.test(n)
            t = np.asarray(tr.time_s)
            step = max(1, int(round(1.0 / (DECIMATE_HZ * float(np.median(np.diff(t)))))))
            idx = np.nonzero(t >= test.start_s)[0][::step]
            ds.index[n] = idx
            # the window of analysis.step.levels, on the simulation's samples (the same grid)
            pre = np.nonzero((t < test.start_s) & (t >= test.start_s - 5.0))[0]
            ds.pre[n] = pre if pre.size else np.array([0])
            for sig in signals_of(test, tr):
                y = np.asarray(tr.signals[sig])
                lv = levels(t, y, test.start_s)
                ds.scale[(n, sig)] = max(float(np.ptp(y[t >= test.start_s])), 1e-6)
                ds.noise[(n, sig)] = lv.noise_std
                ds.level[(n, sig)] = lv.initial
            if "gate" in signals_of(test, tr):
                ds.scale[(n, LEVEL)] = LEVEL_SCALE_PU
                ds.noise[(n, LEVEL)] = LEVEL_ACCURACY_PU
        return ds

    def size(self, key) -> int:
        """Entries of a (test, signal) in the residual."""
        return 1 if key[1] == LEVEL else self.index[key[0]].size

    def rows(self, tests=None) -> dict:
        """Test -> slice of its rows in the stacked residual."""
        out, i = {}, 0
        for n in tests or self.tests:
            size = sum(self.size(key) for key in self.pairs([n]))
            out[n] = slice(i, i + size)
            i += size
        return out

    def pairs(self, tests=None):
        """Every (test, signal) of the residual, the stroke's initial level included."""
        for n in tests or self.tests:
            for sig in signals_of(self.plan.test(n), self.traces[n]):
                yield n, sig
            if (n, LEVEL) in self.scale:
                yield n, LEVEL


def at_step(plan: Plan, step_s: float) -> Plan:
    """``plan`` integrated at ``step_s`` or the nearest step that divides a sample, if that is
    coarser than its own (the diagnosis' search, :attr:`Validation.search_step_s`); the plan
    itself otherwise."""
    rate = plan.simulation.sample_rate_hz
    per_sample = max(1, int(round(1.0 / (rate * step_s))))
    coarse = 1.0 / (rate * per_sample)
    if coarse <= plan.simulation.step_s * (1 + 1e-9):
        return plan
    sim = plan.simulation.model_copy(update={"step_s": coarse})
    out = plan.model_copy(update={"simulation": sim})
    try:
        out._check()  # an extension the coarse step cannot integrate (a fine elastic column)
    except ValueError:
        return plan
    return out


def signals_of(test, trace) -> list[str]:
    """The signals compared for a test: its recorded ones of :data:`COMPARED`, the island's
    frequency in closed loop; a test replayed from its recorded stroke (a gate-control ramp,
    a gate's play-back) compares all but the stroke and the governor's output (the stroke is
    the input; the governor is not in the loop)."""
    if procedure(test.disturbance).replayed_by(test.disturbance).stroke:
        return [s for s in COMPARED if s in trace.signals and s not in ("gate", "pid_out")]
    sigs = [s for s in COMPARED if s in trace.signals]
    if test.mode == "closed_loop" and "freq_dev" in trace.signals:
        sigs.append("freq_dev")
    return sigs


def residuals(ds: Dataset, plan: Plan, tests=None, sims: dict | None = None) -> dict:
    """Normalised residual vectors by (test, signal) for a candidate plan."""
    out = {}
    for n in tests or ds.tests:
        test = plan.test(n)
        tr = ds.traces[n]
        sim = sims[n] if sims is not None else replay(plan, test, tr)
        idx, pre = ds.index[n], ds.pre[n]
        for sig in signals_of(test, tr):
            y = sim.signals[sig]
            if ds.recorder_lag_s.get(sig):
                from .conventions import recorder_lag

                t = np.asarray(tr.time_s)
                y = recorder_lag(np.asarray(y, dtype=float), ds.recorder_lag_s[sig],
                                 float(t[1] - t[0]))
            y0 = float(np.mean(y[pre]))  # levels(...).initial, without its other figures
            m = np.asarray(tr.signals[sig])[idx] - ds.level[(n, sig)]
            e = ((y[idx] - y0) - m) / ds.scale[(n, sig)]
            if ds.drift_pu > 0:  # the best drift through the disturbance, bounded
                rel = np.asarray(tr.time_s)[idx] - test.start_s
                bound = ds.drift_pu / ds.scale[(n, sig)] / max(float(rel[-1]), 1e-9)
                slope = (e @ rel) / max(float(rel @ rel), 1e-300)
                e = e - min(max(slope, -bound), bound) * rel
            out[(n, sig)] = e
            if sig == "gate" and (n, LEVEL) in ds.scale:
                out[(n, LEVEL)] = np.array([(y0 - ds.level[(n, sig)]) / ds.scale[(n, LEVEL)]])
    return out


def stack(res: dict) -> np.ndarray:
    """One vector; each (test, signal) weighted by 1/sqrt(its samples)."""
    return np.concatenate([v / math.sqrt(v.size) for v in res.values()])


def nrmse_table(res: dict) -> dict:
    """NRMSE by test and signal from normalised residuals."""
    table: dict = {}
    for (n, sig), e in res.items():
        if sig != LEVEL:
            table.setdefault(n, {})[sig] = float(np.sqrt(np.mean(e**2)))
    return table


def noise_floor(ds: Dataset, tests=None) -> float:
    """The stacked cost a perfect model would leave: the measurement noise alone."""
    total = 0.0
    for n, sig in ds.pairs(tests):
        total += (ds.noise[(n, sig)] / ds.scale[(n, sig)]) ** 2
    return total


@dataclass(frozen=True)
class Fit:
    """The outcome of a least-squares fit.

    ``x`` are the parameters scaled to [0, 1] in their bounds, ``jacobian`` the stacked
    residual's derivative with respect to ``x`` and ``residual`` the stacked residual there.
    """

    values: dict
    uncertainty: dict
    cost: float
    n_samples: int
    warnings: list
    evaluations: int
    x: np.ndarray = None
    jacobian: np.ndarray = None
    residual: np.ndarray = None


def block_sizes(ds: Dataset, tests=None) -> list[int]:
    """The sizes of the stacked residual's blocks, one per (test, signal), in its order."""
    return [ds.size(key) for key in ds.pairs(tests)]


HAC_BANDWIDTH = 10.0
"""The Bartlett window of :func:`hac_covariance` spans this many correlation lengths of a
block's residual (at least the Newey-West rule's lags)."""


def hac_covariance(jacobian: np.ndarray, residual: np.ndarray, blocks: list[int]) -> np.ndarray:
    """The sandwich covariance of least-squares parameters whose residuals are correlated.

    ``H^-1 S H^-1`` with ``H = J^T J`` and ``S`` the long-run covariance of the scores
    ``g_t = J_t r_t``: within each block (a test's signal) their autocovariances weighted by a
    Bartlett window of :data:`HAC_BANDWIDTH` correlation lengths of the block's residual (a
    heteroscedasticity- and autocorrelation-consistent estimate, Newey and West 1987), the
    blocks independent of each other. A model's error is structured, not white: neighbouring
    samples of it carry no new information, and the window counts them as one.

    Parameters
    ----------
    jacobian : (n, k) array
        Derivative of the stacked residual with respect to the parameters.
    residual : (n,) array
        The stacked residual at the fit.
    blocks : list of int
        The sizes of the residual's blocks, in order (summing to ``n``).
    """
    k = jacobian.shape[1]
    s = np.zeros((k, k))
    i = 0
    for size in blocks:
        j_b, r_b = jacobian[i:i + size], residual[i:i + size]
        i += size
        g = j_b * r_b[:, None]
        if size < 4:
            s += g.T @ g
            continue
        nw = 4.0 * (size / 100.0) ** (2.0 / 9.0)
        lags = int(min(size - 1, max(nw, HAC_BANDWIDTH * correlation_length(r_b))))
        # the scores' cross-covariances at every lag, by FFT
        n_fft = 1 << int(math.ceil(math.log2(2 * size)))
        spectra = np.fft.rfft(g, n_fft, axis=0)
        w = 1.0 - np.arange(lags + 1) / (lags + 1.0)
        for a in range(k):
            for b in range(a, k):
                c = np.fft.irfft(np.conj(spectra[:, a]) * spectra[:, b], n_fft)
                # c[l] = sum_t g_a[t] g_b[t + l]; c[-l] the other side
                total = w[0] * c[0] + np.sum(w[1:] * (c[1:lags + 1] + c[n_fft - lags:][::-1]))
                s[a, b] += total
                if a != b:
                    s[b, a] += total
    h_inv = np.linalg.pinv(jacobian.T @ jacobian)
    return h_inv @ s @ h_inv


def effective_samples(res: dict) -> float:
    """The independent samples of a stacked residual's cost (Satterthwaite's effective
    degrees of freedom of a sum of correlated squares).

    Each (test, signal) block of ``n`` samples with the cost ``c`` (its mean square) and the
    correlation length ``l`` (:func:`correlation_length`) counts ``n / l`` samples, weighted by
    its share of the cost: ``(sum c)^2 / sum(c^2 l / n)``. A structured misfit, whose
    neighbouring samples repeat each other, counts as the few samples it is, however finely
    it is sampled; blocks at the noise floor do not outweigh it.
    """
    total, spread = 0.0, 0.0
    for e in res.values():
        e = np.asarray(e, dtype=float)
        c = float(e @ e) / max(e.size, 1)
        length = correlation_length(e) if e.size >= 4 else 1.0
        total += c
        spread += c * c * length / max(e.size, 1)
    return total * total / spread if spread > 0 else float(sum(np.size(e) for e in res.values()))


def correlation_length(residual: np.ndarray) -> float:
    """Samples until the residual's autocorrelation first falls below 1/e (>= 1)."""
    r = residual - residual.mean()
    if r.size < 4 or not np.any(r):
        return 1.0
    spectrum = np.fft.rfft(r, 2 * r.size)
    acf = np.fft.irfft(np.abs(spectrum) ** 2)[: r.size]
    acf = acf / acf[0]
    below = np.nonzero(acf < math.exp(-1))[0]
    return float(max(1, below[0])) if below.size else float(r.size)


def fit_parameters(
    ds: Dataset,
    build: Callable[[dict], Plan],
    names: list[str],
    lower: list[float],
    upper: list[float],
    start: list[float],
    tests=None,
    max_iterations: int = 6,
    identified_by: dict | None = None,
) -> Fit:
    """Fit parameters ``names`` of the plan ``build(values)`` to the bench tests.

    Parameters are scaled to [0, 1] within their bounds. Returns the values, their standard
    uncertainties (NaN when not identified), the final cost and warnings naming the
    parameters the tests cannot identify and the test that would.
    """
    lo, hi = np.asarray(lower, float), np.asarray(upper, float)
    span = hi - lo
    x0 = np.clip((np.asarray(start, float) - lo) / span, 1e-6, 1 - 1e-6)
    evals = 0

    def fun(x):
        nonlocal evals
        evals += 1
        values = dict(zip(names, lo + span * x, strict=True))
        try:
            return stack(residuals(ds, build(values), tests))
        except SimulationError:
            return np.full(sum(ds.size(key) for key in ds.pairs(tests)), 1e3)

    # a few Gauss-Newton iterations suffice: a cost known to 1e-4 is far within the noise
    sol = least_squares(fun, x0, bounds=(0.0, 1.0), diff_step=1e-3, max_nfev=max_iterations,
                        x_scale=1.0, xtol=1e-4, ftol=1e-4)
    values = dict(zip(names, (lo + span * sol.x).tolist(), strict=True))
    r = sol.fun
    n = r.size
    k = len(names)
    jac = sol.jac / span  # d residual / d parameter (physical units)
    inflate = correlation_length(r)
    s2 = float(r @ r) / max(n - k, 1) * inflate
    warnings = []
    unc = {}
    jtj = jac.T @ jac
    col = np.sqrt(np.diag(jtj))
    try:
        cov = np.linalg.pinv(jtj) * s2
        # the sandwich of the structured residual, where it is the larger (see hac_covariance)
        hac = hac_covariance(jac, r, block_sizes(ds, tests))
        scale = np.sqrt(np.maximum(np.diag(hac), 0.0) / np.maximum(np.diag(cov), 1e-300))
        scale = np.maximum(scale, 1.0)
        cov = cov * np.outer(scale, scale)
    except np.linalg.LinAlgError:
        cov = np.full((k, k), np.nan)
    for i, name in enumerate(names):
        unc[name] = float(np.sqrt(cov[i, i])) if cov[i, i] >= 0 else float("nan")
        rel = col[i] * span[i] / (np.linalg.norm(r) + 1e-12)
        if col[i] == 0 or rel < 1e-3:
            unc[name] = float("nan")
            values[name] = float(start[i])  # not identified: the starting value stands
            where = (identified_by or {}).get(name)
            warnings.append(f"{name}: the tests used ({', '.join(f'#{t}' for t in (tests or ds.tests))}) "
                            f"do not identify it" + (f"; {where} would identify it" if where else ""))
    d = np.sqrt(np.abs(np.diag(cov))) if np.all(np.isfinite(cov)) else np.zeros(k)
    if k > 1 and np.all(d > 0):
        corr = cov / np.outer(d, d)
        for i in range(k):
            for j in range(i + 1, k):
                if abs(corr[i, j]) > 0.98:
                    warnings.append(f"{names[i]} and {names[j]} are correlated ({corr[i, j]:+.2f}): "
                                    "the tests identify a combination of them, not each")
    return Fit(values, unc, float(r @ r), n, warnings, evals, sol.x, sol.jac, r)
