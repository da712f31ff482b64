"""The bench's recordings of a campaign's tests, with the plant playing the unit.

For each test (a plain dict, as in the plan's YAML) the plant is simulated from its own steady
state at the test's P0 and gross head; the bench records the channels the test's
``recording`` section names, in their engineering units, with what a real recorder adds:

* the record starts ``PRE_S`` seconds before the test's own record (so ``start_s + PRE_S``
  before the disturbance) and runs ``POST_S`` past its end, on the recorder's own clock;
* per-channel white noise and a DC offset (drawn from the seed: size and sign), in the
  channel's unit, relative to the channel's range; the bench's computed channels (the
  island's Sim_pmec, Sim_pelec, the injected frequency, the PSS voltage) are digital: no
  recorder noise of their own. The bench measures TU_pelec with a small noise of its own
  (``BENCH_NOISE_FRAC``) and the transducer's offset; Sim_pmec and Sim_pelec carry those,
  and in the island that noise goes through the bench's swing equation (it drives the
  simulated frequency), and Sim_pelec's level is ONE such sample at t = 0-. The recorder
  adds its own, larger noise on the TU_pelec channel;
* quantisation: 12-bit for the measured power channels, 16-bit for the others, over the
  channel's range (the COMTRADE file's own 16-bit integers on top);
* CSV: tab-delimited, decimal point, a comment line, a unit row, one unmapped channel (the
  net head). COMTRADE: IEEE C37.111-2013 ASCII ``.cfg``/``.dat``, written here, with the
  trigger at the disturbance.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .params import PlantParams
from .recorder import Recorder, acquire, coloured, drift
from .unit import simulate

PRE_S = 2.5
POST_S = 1.5

# signal -> (range low, range high in pu-independent terms: built per plant), noise, offset,
# bits, measured (True) or computed by the bench (False)
_NOISE_FRAC = {"pid_out": 1e-4, "gate": 4e-4, "TU_pelec": 8e-4, "TU_pmec": 1.2e-3,
               "head": 1e-3}
_OFFSET_FRAC = {"gate": 8e-4, "TU_pelec": 8e-4, "TU_pmec": 6e-4, "pid_out": 5e-5}
BENCH_NOISE_FRAC = 1e-4
"""Noise of the bench's own TU_pelec measurement [share of the range], in its island."""
_BITS = {"TU_pelec": 12, "TU_pmec": 12}


def _ranges(p: PlantParams) -> dict:
    """Channel ranges in the recorded unit's base (Hz, %, mm, MW, pu, m)."""
    f0 = p.rated_frequency_hz
    return {
        "freq_dev": (-0.1 * f0, 0.1 * f0),  # Hz
        "pid_out": (-10.0, 110.0),  # %
        "gate": (p.stroke_closed_mm - 20.0, p.stroke_open_mm + 20.0),  # mm
        "TU_pelec": (-0.1 * p.rated_mva, 1.3 * p.rated_mva),  # MW
        "TU_pmec": (-0.1 * p.rated_mva, 1.3 * p.rated_mva),
        "Sim_pmec": (-0.1 * p.rated_mva, 1.3 * p.rated_mva),
        "Sim_pelec": (-0.1 * p.rated_mva, 1.3 * p.rated_mva),
        "pss_dv": (-0.2, 0.2),
        "head": (0.0, 1.5 * p.rated_head_m),
    }


def _to_unit(p: PlantParams, signal: str, unit: str, run_signals: dict) -> np.ndarray:
    """A plant signal in the channel's unit."""
    s = run_signals
    f0 = p.rated_frequency_hz
    if signal == "freq_dev":
        return {"Hz": f0, "mHz": 1000.0 * f0, "pu": 1.0}[unit] * s["freq_dev"]
    if signal == "pid_out":
        return {"%": 100.0, "pu": 1.0}[unit] * s["pid_out"]
    if signal == "gate":
        if unit == "mm":
            return p.stroke_closed_mm + s["gate"] * p.stroke_span_mm
        return {"%": 100.0, "pu": 1.0}[unit] * s["gate"]
    if signal in ("TU_pelec", "TU_pmec", "Sim_pmec", "Sim_pelec"):
        if unit == "MW":
            return s[signal].copy()
        if unit == "pu":
            return s[signal] / p.rated_turbine_mw
    if signal == "pss_dv" and unit == "pu":
        return s["pss_dv"].copy()
    if signal == "head" and unit == "m":
        return s["head_m"].copy()
    if signal == "flow" and unit == "m3/s":
        return s["flow_m3s"].copy()
    raise ValueError(f"no conversion of {signal} to {unit!r}")


def drive_of(p: PlantParams, disturbance: dict):
    """(mode, drive(tau)) of a disturbance section of the plan language."""
    d = disturbance
    kind = d["kind"]
    if kind == "frequency_step":
        a = float(d["amplitude_pu"])
        return "frequency", lambda tau: a
    if kind in ("frequency_ramp", "gate_ramp"):
        r, dur = float(d["rate_pu_per_s"]), float(d["ramp_duration_s"])
        return ("frequency" if kind == "frequency_ramp" else "gate"), (
            lambda tau: r * (tau if tau < dur else dur))
    if kind == "frequency_sweep":
        c, T = float(d["crest_pu"]), float(d["sweep_duration_s"])
        f0, f1 = float(d.get("start_hz", 0.01)), float(d.get("end_hz", 5.0))
        if d.get("law", "logarithmic") == "logarithmic":
            lr = math.log(f1 / f0)

            def sweep(tau):
                if tau > T:
                    return 0.0
                return c * math.sin(2.0 * math.pi * f0 * T / lr * (math.exp(lr * tau / T) - 1.0))
        else:
            def sweep(tau):
                if tau > T:
                    return 0.0
                return c * math.sin(2.0 * math.pi * (f0 * tau + (f1 - f0) * tau * tau / (2 * T)))
        return "frequency", sweep
    if kind == "sinus":
        c, fr = float(d["crest_pu"]), float(d["frequency_hz"])
        dur = d.get("sinus_duration_s") or math.inf
        return "frequency", lambda tau: 0.0 if tau > dur else c * math.sin(2 * math.pi * fr * tau)
    if kind == "load_step":
        dp = float(d["amplitude_pu"]) * p.rated_turbine_mw
        return "island", lambda tau: dp
    raise ValueError(f"the plant's bench has no {kind!r} disturbance")


def record_test(p: PlantParams, plan: dict, test: dict, seed: int, sample_rate_hz=None,
                quiet: bool = False, recorder: Recorder | None = None):
    """Simulate and record one test: (time [s], {channel: values}, {channel: unit}, t_dist).

    ``quiet``: no noise, offsets or quantisation (the plant's own signals, for development).
    ``recorder``: the recorder's conventions (:mod:`tests.plant.recorder`; the bench's first
    recorder if absent).
    """
    recorder = recorder or Recorder()
    rec = test["recording"]
    fs = float(sample_rate_hz or plan.get("simulation", {}).get("sample_rate_hz", 100.0))
    start = float(test.get("start_s", 10.0))
    duration = float(test["duration_s"])
    op = test["operating_point"]
    if op.get("power_mw") is None:
        raise ValueError(f"test #{test['number']}: the plant's bench starts from a power P0")
    pre = start + PRE_S
    total = pre + (duration - start) + POST_S
    mode, drive = drive_of(p, test["disturbance"])
    rng = np.random.default_rng(seed)
    n = int(math.floor(total * fs + 1e-9)) + 1
    ranges = _ranges(p)
    width = {k: hi - lo for k, (lo, hi) in ranges.items()}
    # the bench's own measurement of TU_pelec (what its island computation reads) and the
    # recorder's noise on top of it on the TU_pelec channel
    on = 0.0 if quiet else 1.0
    pelec_noise = np.random.default_rng([seed, 1]).normal(
        0.0, on * BENCH_NOISE_FRAC * width["TU_pelec"], n)  # the bench's own stream
    recorder_noise = rng.normal(0.0, on * _NOISE_FRAC["TU_pelec"] * width["TU_pelec"], n)
    run = simulate(p, mode=mode, drive=drive, duration_s=total, start_s=pre,
                   power_mw=float(op["power_mw"]), gross_head_m=op.get("gross_head_m"),
                   feedback=test.get("feedback") or plan.get("governor", {}).get("feedback"),
                   pss=bool(test.get("pss", False)), sample_rate_hz=fs,
                   pelec_noise_mw=pelec_noise, fine=recorder.fine)
    raw = dict(run.signals)
    raw["head"] = raw["head_m"]
    per_sample = max(1, round(1.0 / (fs * p.dt_s))) if recorder.fine else 1
    s = acquire(raw, per_sample, p.dt_s, recorder)
    s["head_m"] = s["head"]  # the recorded head, through its channel's conventions
    bench_pel = raw["TU_pelec"][::per_sample]  # what the bench itself reads (no recorder)
    offsets = {k: on * v * width[k] * rng.uniform(0.5, 1.5) * rng.choice([-1.0, 1.0])
               for k, v in _OFFSET_FRAC.items()}
    # what the bench computes from its measured TU_pelec
    m = s["TU_pelec"].size
    # the recorder's further conventions, from a stream of their own (the default recorder
    # draws nothing from it): a coloured share of each channel's noise, a drift of its zero
    extra = np.random.default_rng([seed, 2])
    share = recorder.coloured_share if recorder.noise_colour_s > 0 else 0.0
    white = math.sqrt(1.0 - share)

    def colour(signal: str, size: int) -> np.ndarray:
        """The coloured share of a channel's noise, and its drift [range's unit]."""
        out = np.zeros(size)
        if on and share > 0 and signal in _NOISE_FRAC:
            out += (math.sqrt(share) * _NOISE_FRAC[signal] * width[signal]
                    * coloured(extra, size, recorder.noise_colour_s * fs))
        if on and recorder.drift_frac.get(signal):
            out += drift(size, recorder.drift_frac[signal] * width[signal])
        return out

    pel_bench = bench_pel + pelec_noise[:m] + offsets["TU_pelec"]
    pel_meas = (s["TU_pelec"] + pelec_noise[:m] + offsets["TU_pelec"]
                + white * recorder_noise[:m] + colour("TU_pelec", m))
    if mode == "island":
        s["Sim_pmec"] = s["Sim_pmec"] + offsets["TU_pelec"]  # its noise is already in
        s["Sim_pelec"] = s["Sim_pelec"] + offsets["TU_pelec"]
    else:
        s["Sim_pmec"] = pel_bench.copy()
        s["Sim_pelec"] = np.full_like(pel_bench, pel_bench[max(int(round(pre * fs)) - 1, 0)])
    s["TU_pelec"] = pel_meas
    channels, units = {}, {}
    mapped = dict(rec["channels"])
    if rec["file"].lower().endswith(".csv") and "head" not in mapped:
        mapped["head"] = {"name": "Net_head", "unit": "m"}  # recorded, not mapped by the plan
    for signal, ch in mapped.items():
        unit = ch.get("unit", "pu")
        y = _to_unit(p, signal, unit, s)
        key = signal if signal in ranges else None
        if signal in _NOISE_FRAC and signal != "TU_pelec":
            y = y + (white * rng.normal(0.0, on * _NOISE_FRAC[signal] * width[signal], y.size)
                     + colour(signal, y.size)) * _unit_scale(p, signal, unit)
        if signal in offsets and signal != "TU_pelec":
            y = y + offsets[signal] * _unit_scale(p, signal, unit)
        if key is not None and not quiet:
            bits = recorder.bits.get(key, _BITS.get(key, 16))
            lsb = width[key] / 2 ** bits * _unit_scale(p, signal, unit)
            y = np.round(y / lsb) * lsb
        scale, off = float(ch.get("scale", 1.0)), float(ch.get("offset", 0.0))
        channels[ch["name"]] = (y - off) / scale
        units[ch["name"]] = unit
    return np.arange(m) / fs, channels, units, pre


def _unit_scale(p: PlantParams, signal: str, unit: str) -> float:
    """The channel's unit per the range's unit (the ranges are in Hz, %, mm, MW, pu, m)."""
    if signal == "freq_dev":
        return {"Hz": 1.0, "mHz": 1000.0, "pu": 1.0 / p.rated_frequency_hz}[unit]
    if signal in ("pid_out",):
        return {"%": 1.0, "pu": 0.01}[unit]
    if signal == "gate":
        return {"mm": 1.0, "%": 100.0 / p.stroke_span_mm, "pu": 1.0 / p.stroke_span_mm}[unit]
    if signal in ("TU_pelec", "TU_pmec", "Sim_pmec", "Sim_pelec"):
        return {"MW": 1.0, "pu": 1.0 / p.rated_turbine_mw}[unit]
    return 1.0


# ---------------------------------------------------------------------- files


def write_csv(path: Path, time_s, channels: dict, units: dict, time_name="Time") -> Path:
    names = list(channels)
    cols = [np.asarray(time_s)] + [np.asarray(channels[k]) for k in names]
    lines = ["# BERTA bench recorder export (plant campaign)",
             "\t".join([time_name] + names), "\t".join(["s"] + [units[k] for k in names])]
    data = np.column_stack(cols)
    for row in data:
        lines.append("\t".join(f"{v:.7g}" for v in row))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def write_comtrade(path: Path, time_s, channels: dict, units: dict, trigger_s: float,
                   station="Plant bench", f0=60.0) -> list[Path]:
    """IEEE C37.111-2013 ASCII .cfg/.dat, 16-bit integers with a = range / 65534 per channel."""
    cfg, dat = path.with_suffix(".cfg"), path.with_suffix(".dat")
    names = list(channels)
    n = len(time_s)
    fs = 1.0 / float(np.median(np.diff(time_s)))
    ints, lines = [], [f"{station},BERTA-RT,2013", f"{len(names)},{len(names)}A,0D"]
    for i, k in enumerate(names):
        y = np.asarray(channels[k], float)
        lo, hi = float(y.min()), float(y.max())
        mid, half = 0.5 * (lo + hi), max(0.5 * (hi - lo), 1e-6) * 1.05
        a = half / 32767.0
        iv = np.round((y - mid) / a).astype(int)
        ints.append(iv)
        lines.append(f"{i + 1},{k},,,{units[k]},{a:.10g},{mid:.10g},0,-32767,32767,1,1,P")
    t0 = 43200.0  # 12:00:00 on the recorder's clock
    trig = t0 + trigger_s - float(time_s[0])

    def stamp(sec):
        h, rem = divmod(sec, 3600.0)
        m, s_ = divmod(rem, 60.0)
        return f"08/03/2027,{int(h):02d}:{int(m):02d}:{s_:09.6f}"

    lines += [f"{f0:g}", "1", f"{fs:g},{n}", stamp(t0), stamp(trig), "ASCII", "1",
              "+1h00,+1h00", "0,0"]
    cfg.write_text("\r\n".join(lines) + "\r\n", encoding="utf-8")
    us = np.round((np.asarray(time_s) - time_s[0]) * 1e6).astype(np.int64)
    rows = np.column_stack([np.arange(1, n + 1), us] + ints)
    dat.write_text("\r\n".join(",".join(map(str, r)) for r in rows) + "\r\n", encoding="ascii")
    return [cfg, dat]


def write_test_recording(p: PlantParams, plan: dict, test: dict, plan_dir, seed: int,
                         quiet: bool = False, recorder: Recorder | None = None) -> list:
    """Write one test's recording where its ``recording.file`` says (CSV or COMTRADE)."""
    rec = test["recording"]
    path = Path(plan_dir) / rec["file"]
    path.parent.mkdir(parents=True, exist_ok=True)
    time_s, channels, units, t_dist = record_test(p, plan, test, seed, quiet=quiet,
                                                  recorder=recorder)
    if path.suffix.lower() in (".cfg", ".dat"):
        return write_comtrade(path, time_s, channels, units, t_dist,
                              station=plan.get("campaign", {}).get("plant", "Plant"),
                              f0=p.rated_frequency_hz)
    return [write_csv(path, time_s, channels, units, rec.get("time_channel") or "Time")]
