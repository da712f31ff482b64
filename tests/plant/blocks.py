"""Pieces of the plant's simulator (:mod:`tests.plant.unit`): the water's layout and steady
states, the generator's powers, the PSS chain's forward pass, the delayed signals' history."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .params import PlantParams, Steady


def interp_hist(hist, t, dt):
    """Value of a stored step history at time ``t`` (held before 0 and after the last)."""
    x = t / dt
    if x <= 0.0:
        return hist[0]
    i = int(x)
    if i >= len(hist) - 1:
        return hist[-1]
    f = x - i
    return hist[i] + f * (hist[i + 1] - hist[i])


@dataclass
class Water:
    """The conduits' layout in per unit: optional tunnel + chamber, then a rigid column or
    ``nsec`` lumped elastic sections (inertances ``L``, compliances ``C``)."""

    phi_t: float  # tunnel's loss coefficient
    phi_p: float  # penstock side's (rigid column, or spread over the sections)
    tw: float  # rigid column's water starting time (chamber or reservoir to turbine)
    tw_t: float = 0.0  # tunnel's
    filling: float = 1.0  # chamber's F
    nsec: int = 0
    L: list = field(default_factory=list)
    C: list = field(default_factory=list)
    phi_s: float = 0.0
    x0: list = field(default_factory=list)  # initial states


def water_layout(p: PlantParams, ss: Steady) -> Water:
    phi = p.phi_total
    phi_t = phi * p.tunnel_loss_share if p.surge_tank else 0.0
    w = Water(phi_t=phi_t, phi_p=phi - phi_t, tw=p.tw_s)
    q0, gross = ss.flow, ss.gross
    if p.surge_tank:
        w.tw_t, w.filling = p.tw_tunnel_s, p.chamber_filling_s
        w.x0 += [q0, gross - phi_t * q0 * q0]
    te = p.te_s
    if te is None:
        w.x0 += [q0]
        return w
    n = w.nsec = max(4, min(12, int(te / 0.025)))
    tw_pen = p.tw_penstock_s
    cs = te * te / tw_pen / n
    w.L = [tw_pen / n] * n
    w.L[0] += p.tw_s - tw_pen  # the rigid intake before the penstock
    w.C = [cs] * n
    w.C[-1] = 0.5 * cs  # the turbine's node: half a section
    w.phi_s = w.phi_p / n
    h_up0 = gross - phi_t * q0 * q0
    w.x0 += [q0] * n + [h_up0 - (i + 1) * w.phi_s * q0 * q0 for i in range(n)]
    return w


class Electric:
    """The air-gap, terminal and bench-measured powers of the generator on the grid."""

    def __init__(self, p: PlantParams):
        self.S = p.rated_mva
        self.X = p.xq_pu + p.grid_x_pu
        self.E = p.emf_pu
        self.ra = p.ra_pu
        self.ra_b = p.ra_pu if p.bench_ra_pu is None else p.bench_ra_pu
        self.no_swing = p.tu_pelec_is_pmec

    def angle(self, pm_mw: float) -> float:
        """The steady rotor angle behind Xq for the air-gap power ``pm_mw`` [rad].

        With ``emf_pu`` None the excitation is set here, once, so that the unit delivers its
        power to the infinite bus at unity power factor (``E cos delta0 = V``); then held.
        """
        if self.no_swing:
            return 0.0
        px = pm_mw / self.S * self.X
        if self.E is None:
            self.E = math.hypot(1.0, px)
            return math.atan(px)
        return math.asin(min(0.99, px / self.E))

    def powers(self, delta: float, pm_mw: float, e_pu: float | None = None
               ) -> tuple[float, float]:
        """(terminal power, bench's raw measured power incl. its loss estimate) [MW]; ``e_pu``
        the voltage behind Xq where it varies (the flux-decay model), else the one held."""
        if self.no_swing:
            return pm_mw, pm_mw
        E, X, S = (self.E if e_pu is None else e_pu), self.X, self.S
        pag = E * math.sin(delta) / X * S
        i2 = (E * E + 1.0 - 2.0 * E * math.cos(delta)) / (X * X)
        pt = pag - self.ra * i2 * S
        return pt, pt + self.ra_b * i2 * S


def pss_forward(x, k, f, bands, dx):
    """The PSS's bands on the island frequency ``f``, their states from ``x[k]`` on.

    Writes the states' derivatives into ``dx`` and returns ``(v, a, b)``: the summed output
    and its time derivative as ``a * df/dt + b`` (linear in the frequency's derivative,
    which the caller solves for).
    """
    vp = va = vb = 0.0
    for tw_b, ks, lls in bands:
        ww = f - x[k]
        dx[k] = ww / tw_b
        xv, xa, xb = ks * ww, ks, -ks * ww / tw_b  # value, d/d(df/dt), rest
        k += 1
        for a, t2 in lls:
            s = x[k]
            ds = (xv - s) / t2
            dx[k] = ds
            xv, xa, xb = a * xv + (1.0 - a) * s, a * xa, a * xb + (1.0 - a) * ds
            k += 1
        vp += xv
        va += xa
        vb += xb
    return vp, va, vb
