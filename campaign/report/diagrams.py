"""Block diagrams of the unit's model drawn with matplotlib patches (Figures 1, 5 and 6).

Each function returns a :class:`matplotlib.figure.Figure` of the diagram with the plan's
values written in its blocks, so the diagram is the model that was run, not a picture of a
typical one.
"""

from __future__ import annotations

from matplotlib.figure import Figure
from matplotlib.patches import Circle, FancyArrowPatch, Rectangle

from .style import COLORS, house_style, new_figure

BLOCK_FACE = "#eef3f8"
LINE = "#222222"


class _Canvas:
    """A drawing area in diagram units (x to the right, y up), without axes."""

    def __init__(self, width: float, height: float, height_in: float):
        self.fig = new_figure(height_in)
        self.fig.set_layout_engine("none")
        self.ax = self.fig.add_axes((0.005, 0.01, 0.99, 0.98))
        self.ax.set_xlim(0, width)
        self.ax.set_ylim(0, height)
        self.ax.set_axis_off()
        self.ax.grid(False)

    def block(self, x, y, text, w=None, h=None, face=BLOCK_FACE, size=6.5):
        """A block centred at (x, y), sized to its text; returns (left, right, bottom, top)."""
        lines = text.split("\n")
        w = max(w or 0.0, 0.115 * max(len(t) for t in lines) + 0.4)
        h = max(h or 0.0, 0.3 * len(lines) + 0.25)
        self.ax.add_patch(Rectangle((x - w / 2, y - h / 2), w, h, fc=face, ec=LINE, lw=0.8))
        self.ax.text(x, y, text, ha="center", va="center", fontsize=size)
        return (x - w / 2, x + w / 2, y - h / 2, y + h / 2)

    def summer(self, x, y, signs: dict[str, str], r=0.22, product=False):
        """A summing (or product) junction; ``signs`` maps 'w', 's', 'n', 'e' to '+'/'-'."""
        self.ax.add_patch(Circle((x, y), r, fc="white", ec=LINE, lw=0.8))
        self.ax.text(x, y, "×" if product else "Σ", ha="center", va="center", fontsize=7)
        offsets = {"w": (-r - 0.12, r + 0.1), "s": (r + 0.1, -r - 0.14),
                   "n": (r + 0.1, r + 0.14), "e": (r + 0.12, r + 0.1)}
        for side, sign in signs.items():
            dx, dy = offsets[side]
            self.ax.text(x + dx, y + dy, sign, ha="center", va="center", fontsize=7)

    def arrow(self, points, label=None, label_at=0, label_pos="above", head=True):
        """A polyline from the first point to the last, an arrow head at the end."""
        xs = [p[0] for p in points]
        ys = [p[1] for p in points]
        if len(points) > 2:
            self.ax.plot(xs[:-1], ys[:-1], color=LINE, lw=0.8)
        self.ax.add_patch(FancyArrowPatch(points[-2], points[-1],
                                          arrowstyle="-|>" if head else "-",
                                          mutation_scale=7, color=LINE, lw=0.8,
                                          shrinkA=0, shrinkB=0))
        if label:
            (x0, y0), (x1, y1) = points[label_at], points[label_at + 1]
            dy = 0.14 if label_pos == "above" else -0.16
            va = "bottom" if label_pos == "above" else "top"
            if label_pos == "left":
                self.ax.text(x0 - 0.08, (y0 + y1) / 2, label, ha="right", va="center",
                             fontsize=7, color=COLORS["test"])
            else:
                self.ax.text((x0 + x1) / 2, (y0 + y1) / 2 + dy, label, ha="center", va=va,
                             fontsize=7, color=COLORS["test"])

    def dot(self, x, y):
        self.ax.plot([x], [y], "o", color=LINE, ms=2.5)

    def text(self, x, y, s, **kw):
        kw.setdefault("fontsize", 7)
        self.ax.text(x, y, s, **kw)


def turbine_diagram(water_starting_time_s: float, phi_pu: float, a12: float, ab22: float,
                    characteristics: str = "polynomial", head_exponent: float = 1.0,
                    head_blocks=(), conduit_blocks=()) -> Figure:
    """The hydraulic turbine's non-linear model (Figure 1; Equations 4-7, 8-9).

    Parameters
    ----------
    water_starting_time_s : float
        Tw [s] (Equation 1).
    phi_pu : float
        Friction-loss coefficient (Equation 3) [pu].
    a12, ab22 : float
        Speed coefficients of the flow (Equation 5) and of the power (Equation 7).
    characteristics : {'polynomial', 'table'}
        How Q(G) and P(Q) are given (Equations 8-9, or a table like Table 1).
    head_exponent : float
        alpha of ``p_m = h^alpha P(q)`` (``unit.power_head_exponent``; 1 is Equation 7's h).
    head_blocks : sequence of str
        Blocks that make the available head h_in from the gross head (the model extensions
        that act on the head: a surge chamber, a tailwater rise), drawn in a row beneath.
    conduit_blocks : sequence of str
        Blocks that replace the rigid column's 1 / (Tw·s) (an elastic penstock).
    """
    src = "Eq. 8" if characteristics == "polynomial" else "Table 1"
    src9 = "Eq. 9" if characteristics == "polynomial" else "Table 1"
    head_blocks, conduit_blocks = list(head_blocks), list(conduit_blocks)
    below = 1.5 if head_blocks else 0.0  # the row of the head's blocks, in diagram units
    with house_style():
        c = _Canvas(15.0, 6.4 + below, 3.0 * (6.4 + below) / 6.4)
        if head_blocks:
            _head_row(c, head_blocks, -0.75)
        c.ax.set_ylim(-below, 6.4)
        y_top, y_mid, y_low = 5.3, 3.0, 1.1
        # gate -> Q(G) -> x (1 + a12 dw) -> q_g'
        c.arrow([(0.2, y_top), (1.3, y_top)], "G [pu]")
        _, r, _, _ = c.block(2.0, y_top, f"Q(G)\n{src}")
        c.arrow([(r, y_top), (3.5, y_top)], "q_g")
        l2, r2, _, t2 = c.block(4.6, y_top, f"× (1 + a12·Δω)\na12 = {a12:g}")
        c.arrow([(4.6, 6.3), (4.6, t2)], "Δω", label_pos="left")
        # h_in - h - phi q^2 -> 1/(Tw s) -> q
        c.arrow([(0.2, y_mid), (1.58, y_mid)], "h_in")
        c.summer(1.8, y_mid, {"w": "+", "n": "−", "s": "−"})
        c.arrow([(2.02, y_mid), (2.8, y_mid)])
        column = (" + ".join(conduit_blocks) if conduit_blocks
                  else f"1 / (Tw·s)\nTw = {water_starting_time_s:.2f} s")
        w3 = max(2.1, 0.115 * max(len(t) for t in column.split("\n")) + 0.4)
        _, r3, _, _ = c.block(2.8 + w3 / 2, y_mid, column)
        x_q = r3 + 0.6
        _, r4, _, t4 = c.block(7.6, y_mid, "h = (q / q_g')²\nEq. 6")
        c.arrow([(r3, y_mid), (7.6 - (r4 - 7.6), y_mid)], "q")
        c.dot(x_q, y_mid)
        c.arrow([(r2, y_top), (7.6, y_top), (7.6, t4)], "q_g'")
        x_h = r4 + 0.7
        c.arrow([(r4, y_mid), (11.28, y_mid)], "h", label_at=0)
        c.dot(x_h, y_mid)
        # head feedback over the top into the summing junction
        c.arrow([(x_h, y_mid), (x_h, 4.2), (1.8, 4.2), (1.8, y_mid + 0.22)])
        # friction
        c.arrow([(x_q, y_mid), (x_q, y_low), (3.7, y_low)])
        l5, _, _, _ = c.block(2.9, y_low, f"φ·q²\nφ = {phi_pu:.4f}")
        c.arrow([(l5, y_low), (1.8, y_low), (1.8, y_mid - 0.22)])
        # power of the flow at rated head, times h
        c.arrow([(x_q, y_low), (6.9, y_low)])
        _, r6, _, _ = c.block(7.6, y_low, f"P(Q)\n{src9}")
        c.arrow([(r6, y_low), (11.5, y_low), (11.5, y_mid - 0.22)], "p_Q", label_at=0)
        c.summer(11.5, y_mid, {}, product=True)
        if head_exponent != 1.0:
            c.text(11.15, y_mid + 0.3, f"h^{head_exponent:g}", ha="right", va="bottom",
                   fontsize=6.5)
        c.arrow([(11.72, y_mid), (12.1, y_mid)])
        _, r7, _, _ = c.block(13.15, y_mid, f"× (1 + ab22·Δω)\nab22 = {ab22:g}")
        c.arrow([(r7, y_mid), (14.95, y_mid)], "p_m")
        h_text = "h" if head_exponent == 1.0 else f"h^{head_exponent:g}"
        c.text(0.2, 0.15, "Equation 4: Tw·dq/dt = h_in − h − φ·q²;   Equation 7: "
               f"p_m = {h_text}·P(q)·(1 + ab22·Δω), q·η replaced by the rated-head power of "
               "the flow", fontsize=6.5, color=COLORS["load"])
    return c.fig


def _head_row(c: _Canvas, blocks: list[str], y: float) -> None:
    """The row beneath the turbine's diagram, at height ``y``: the gross head through
    ``blocks`` to the available head h_in of Equation 4."""
    x = 0.2
    c.arrow([(x, y), (x + 1.3, y)], "h_gross")
    x += 1.3
    for i, text in enumerate(blocks):
        width = 0.115 * max(len(t) for t in text.split("\n")) + 0.4
        if i:
            c.arrow([(x, y), (x + 0.45, y)])
            x += 0.45
        c.block(x + width / 2, y, text)
        x += width
    c.arrow([(x, y), (x + 1.2, y)], "h_in")
    c.text(x + 1.35, y, "into Equation 4 above",
           ha="left", va="center", fontsize=6.5, color=COLORS["load"])


def governor_diagram(kp: float, ki_per_s: float, kd_s: float, derivative_filter_s: float,
                     permanent_droop_pu: float, feedback: str, frequency_transducer_s: float,
                     dead_band_pu: float, output_min_pu: float, output_max_pu: float,
                     power_transducer_s: float = 0.0, frequency_blocks=(),
                     derivative_frequency_share: float = 0.0) -> Figure:
    """The PID speed governor (Figure 5) with the plan's settings.

    Parameters
    ----------
    derivative_frequency_share : float
        The share of the droop term the derivative leaves out (``governor.derivative_on``):
        0 draws one PID block on the error; above 0 the derivative is its own block, fed by
        the frequency after the dead band (and, below 1, by its share of the droop term).
    frequency_blocks : sequence of str
        Blocks drawn after the frequency transducer (the model extensions that act on the
        frequency into the governor).
    feedback : {'gate', 'pid_output', 'power'}
        The permanent droop's feedback signal.
    """
    fb_text = {"gate": "gate stroke G", "pid_output": "PID output u",
               "power": "power P"}.get(feedback, feedback)
    share = derivative_frequency_share
    split = share > 0 and kd_s > 0
    with house_style():
        # a derivative block of its own takes a row above the others
        c = _Canvas(15.0, 5.6, 2.7) if split else _Canvas(15.0, 5.0, 2.4)
        y, y_fb = 3.5, 1.3
        c.arrow([(0.1, y), (0.7, y)], "Δf")
        _, r, _, _ = c.block(1.75, y, f"1 / (1 + Tf·s)\nTf = {frequency_transducer_s:g} s")
        r_tf = r
        for text in frequency_blocks:
            width = 0.115 * max(len(t) for t in text.split("\n")) + 0.4
            c.arrow([(r, y), (r + 0.35, y)])
            _, r, _, _ = c.block(r + 0.35 + width / 2, y, text, w=width)
        shift = r - r_tf  # what the extensions' blocks take
        c.arrow([(r, y), (3.1 + shift, y)])
        _, r, _, _ = c.block(3.85 + shift, y, f"dead band\n±{dead_band_pu:g} pu")
        x_s = r + 0.55
        c.arrow([(r, y), (x_s - 0.22, y)])
        c.summer(x_s, y, {"w": "−", "n": "−", "s": "−"})
        if split:
            # the derivative's input is tapped at the dead band's output, above the ΔF0 input
            x_tap, y_d = r + 0.1, 4.75
            c.arrow([(x_s, 4.4), (x_s, y + 0.22)])
            c.text(x_s + 0.1, 4.0, "ΔF0", ha="left", va="center", color=COLORS["test"])
        else:
            c.arrow([(x_s, 4.9), (x_s, y + 0.22)], "ΔF0", label_pos="left")
        pid = (f"Kp + Ki/s + Kd·s/(1 + Td·s)\nKp = {kp:g},  Ki = {ki_per_s:g} /s\n"
               f"Kd = {kd_s:g} s,  Td = {derivative_filter_s:g} s")
        if split:
            pid = f"Kp + Ki/s\nKp = {kp:g},  Ki = {ki_per_s:g} /s"
        x_pid = x_s + 2.4
        left, r, _, _ = c.block(x_pid, y, pid)
        c.arrow([(x_s + 0.22, y), (left, y)], "e")
        if split:
            on = "−(Δf + ΔF0)" if share >= 1 else f"−(Δf + ΔF0) + {1 - share:.3g} × droop"
            text = (f"Kd·s/(1 + Td·s)\non {on}\n"
                    f"Kd = {kd_s:g} s,  Td = {derivative_filter_s:g} s")
            width = 0.115 * max(len(t) for t in text.split("\n")) + 0.4
            x_d = max(x_pid, x_s + 0.6 + width / 2)
            _, r_d, _, _ = c.block(x_d, y_d, text)
            c.dot(x_tap, y)
            c.arrow([(x_tap, y), (x_tap, y_d), (x_d - width / 2, y_d)])
            x_add = max(r, r_d) + 0.45
            c.arrow([(r, y), (x_add - 0.22, y)])
            c.arrow([(r_d, y_d), (x_add, y_d), (x_add, y + 0.22)])
            c.summer(x_add, y, {"w": "+", "n": "+"})
            r = x_add - 0.2
        x_lim = r + 1.2
        l2, r2, _, _ = c.block(x_lim, y, f"limits\n{output_min_pu:g} … {output_max_pu:g}")
        c.arrow([(r, y), (l2, y)])
        c.arrow([(r2, y), (14.9, y)], "u: PID output")
        # below the limits block when the extensions' blocks push it under the text
        c.text(14.9, y - (0.55 if shift > 0 else 0.3), "to the servomotor (Figure 6)",
               ha="right", va="top", fontsize=6, color=COLORS["load"])
        # the droop's feedback, right to left
        x_fs = x_pid + 0.9
        if feedback == "power" and power_transducer_s > 0:
            l3, r3, _, _ = c.block(x_lim + 0.6, y_fb,
                                   f"1 / (1 + Tp·s)\nTp = {power_transducer_s:g} s")
            c.arrow([(14.9, y_fb), (r3, y_fb)], fb_text)
            c.arrow([(l3, y_fb), (x_fs + 0.22, y_fb)])
        else:
            c.arrow([(14.9, y_fb), (x_fs + 0.22, y_fb)], fb_text)
        c.summer(x_fs, y_fb, {"e": "+", "s": "−"})
        c.arrow([(x_fs, 0.15), (x_fs, y_fb - 0.22)], "reference (P0, ΔP0)", label_pos="left")
        l4, r4, _, _ = c.block(x_s + 0.9, y_fb, f"R = {permanent_droop_pu:g} pu\npermanent droop")
        c.arrow([(x_fs - 0.22, y_fb), (r4, y_fb)])
        c.arrow([(l4, y_fb), (x_s, y_fb), (x_s, y - 0.22)])
    return c.fig


def servo_diagram(valve_gain_per_s: float, valve_time_constant_s: float,
                  opening_rate_pu_per_s: float, closing_rate_pu_per_s: float,
                  position_min_pu: float, position_max_pu: float, tabulated_valve: bool,
                  dead_time_s: float = 0.0, backlash_pu: float = 0.0, command_blocks=(),
                  water_blocks=()) -> Figure:
    """The gate servomotor chain (Figure 6): position loop, valve, rate and position limits.

    ``command_blocks`` are drawn before the position loop and ``water_blocks`` after the
    servomotor (the model extensions that act there); ``dead_time_s`` and ``backlash_pu``
    add the two classical ones.
    """
    command_blocks = list(command_blocks)
    water_blocks = list(water_blocks)
    if dead_time_s > 0:
        command_blocks.insert(0, f"dead time\n{dead_time_s:g} s")
    if backlash_pu > 0:
        water_blocks.append(f"backlash\n{backlash_pu:g} pu")
    blocks = command_blocks + ["Σ"]
    blocks += [f"Kv\n{valve_gain_per_s:g} /s",
               f"1 / (1 + Tv·s)\nTv = {valve_time_constant_s:g} s",
               ("valve curve (Figure 7)\n" if tabulated_valve else "rate limits\n")
               + f"+{opening_rate_pu_per_s:g} / −{closing_rate_pu_per_s:g} pu/s",
               f"1/s\nlimits {position_min_pu:g} … {position_max_pu:g}"]
    blocks += water_blocks
    with house_style():
        c = _Canvas(15.0, 3.0, 1.6)
        y = 1.9
        x = 0.7
        c.arrow([(0.1, y), (x, y)], "u")
        x_sum = None
        for text in blocks:
            if text == "Σ":
                if x_sum is None and command_blocks:
                    c.arrow([(x, y), (x + 0.45, y)])
                    x += 0.45
                x_sum = x + 0.22
                c.summer(x_sum, y, {"w": "+", "s": "−"})
                x += 0.44
            else:
                width = 0.115 * max(len(t) for t in text.split("\n")) + 0.4
                c.arrow([(x, y), (x + 0.45, y)])
                x += 0.45
                c.block(x + width / 2, y, text)
                x += width
        c.arrow([(x, y), (14.9, y)], "G")
        c.text(14.9, y - 0.3, "gate stroke", ha="right", va="top", fontsize=6,
               color=COLORS["load"])
        x_fb = x + 0.6
        c.dot(x_fb, y)
        c.arrow([(x_fb, y), (x_fb, 0.5), (x_sum, 0.5), (x_sum, y - 0.22)])
    return c.fig


def pss_diagram(bands, output_limit_pu: float, exciter_gain_pu: float,
                voltage_transducer_s: float, load_voltage_coefficient_np: float) -> Figure:
    """The PSS emulator and the excitation system in a closed loop test (Figure 21).

    A PSS model makes a voltage set-point correction from the island's frequency deviation
    (each band: a washout, a gain, its lead-lags; the bands summed and limited); a static
    excitation system (proportional gain KA, voltage transducer TR) turns it into the
    simulated voltage deviation ΔV; the load's electric power varies with it by Np
    (``Sim_pelec = P_load,0 · (1 + Np·ΔV) + ΔP_step``).

    Parameters
    ----------
    bands : sequence of (name, washout_s, gain_pu, lead_lags)
        The PSS bands: Tw [s], Ks [pu], and ``lead_lags`` a sequence of (lead [s], lag [s]).
    output_limit_pu : float
        The PSS output's limit, ± [pu].
    exciter_gain_pu, voltage_transducer_s : float
        KA [pu/pu] and TR [s].
    load_voltage_coefficient_np : float
        Np [pu/pu].
    """
    bands = list(bands) or [("", 0.0, 0.0, ())]
    nb = len(bands)
    height = 3.2 + 1.1 * nb
    with house_style():
        c = _Canvas(15.0, height, 0.62 * height)
        y_top = height - 0.8
        x_in = 1.55
        c.text(0.1, y_top + 0.1, "Δf", ha="left", va="bottom", color=COLORS["test"])
        c.text(0.1, y_top - 0.1, "island", ha="left", va="top", fontsize=6,
               color=COLORS["load"])
        rows_y = [y_top - 1.1 * i for i in range(nb)]
        c.ax.plot([0.1, x_in - 0.25], [y_top, y_top], color="#222222", lw=0.8)
        if nb > 1:
            c.ax.plot([x_in - 0.25, x_in - 0.25], [rows_y[-1], y_top], color="#222222", lw=0.8)
        ends = []
        for (name, tw, ks, lead_lags), y in zip(bands, rows_y, strict=True):
            blocks = [f"s·Tw / (1 + s·Tw)\nTw = {tw:g} s", f"Ks\n{ks:g} pu"]
            blocks += [f"(1 + {a:g}·s) / (1 + {b:g}·s)" for a, b in lead_lags]
            x = x_in - 0.25
            if name:
                c.text(x + 0.4, y + 0.47, f"{name} band", ha="left", va="bottom", fontsize=6,
                       color=COLORS["load"])
            for text in blocks:
                width = 0.115 * max(len(t) for t in text.split("\n")) + 0.4
                c.arrow([(x, y), (x + 0.4, y)])
                x += 0.4
                c.block(x + width / 2, y, text)
                x += width
            ends.append(x)
        x_sum = max(ends) + 0.5
        if nb > 1:  # the bands summed
            for x, y in zip(ends, rows_y, strict=True):
                if y == y_top:
                    c.arrow([(x, y), (x_sum - 0.22, y)])
                else:
                    c.arrow([(x, y), (x_sum, y), (x_sum, y_top - 0.22)])
            c.summer(x_sum, y_top, {"w": "+", "s": "+"})
            x_out = x_sum + 0.22
        else:
            x_out = ends[0]
        _, r_lim, _, _ = c.block(x_out + 1.15, y_top, f"limits\n±{output_limit_pu:g} pu")
        c.arrow([(x_out, y_top), (x_out + 1.15 - (r_lim - x_out - 1.15), y_top)])
        # down to the exciter's row
        y_ex = 1.45
        x_down = r_lim + 0.4
        c.arrow([(r_lim, y_top), (x_down, y_top), (x_down, y_ex + 1.0), (0.9, y_ex + 1.0),
                 (0.9, y_ex), (1.38, y_ex)], "ΔV_PSS: voltage set-point correction", label_at=2)
        c.summer(1.6, y_ex, {"w": "+", "s": "−"})
        _, r_ka, _, _ = c.block(2.85, y_ex, f"KA\n{exciter_gain_pu:g} pu/pu")
        c.arrow([(1.82, y_ex), (2.85 - (r_ka - 2.85), y_ex)])
        x_v = r_ka + 0.8
        l_np, r_np, _, _ = c.block(x_v + 2.35, y_ex, f"× P_load,0 · Np\nNp = "
                                   f"{load_voltage_coefficient_np:g} pu/pu")
        c.arrow([(r_ka, y_ex), (l_np, y_ex)], "ΔV")
        c.dot(x_v, y_ex)
        # the voltage transducer's feedback, beneath
        l_tr, _, _, _ = c.block(x_v - 1.7, 0.45,
                                f"1 / (1 + TR·s)\nTR = {voltage_transducer_s:g} s")
        c.arrow([(x_v, y_ex), (x_v, 0.45), (x_v - 1.7 + (x_v - 1.7 - l_tr), 0.45)])
        c.arrow([(l_tr, 0.45), (1.6, 0.45), (1.6, y_ex - 0.22)])
        x_s2 = r_np + 0.7
        c.arrow([(r_np, y_ex), (x_s2 - 0.22, y_ex)])
        c.summer(x_s2, y_ex, {"w": "+", "n": "+"})
        c.arrow([(x_s2, y_ex + 0.9), (x_s2, y_ex + 0.22)], "P_load,0 + ΔP_step",
                label_pos="left")
        c.arrow([(x_s2 + 0.22, y_ex), (14.9, y_ex)], "Sim_pelec")
        c.text(14.9, y_ex - 0.3, "the island's load", ha="right", va="top", fontsize=6,
               color=COLORS["load"])
    return c.fig
