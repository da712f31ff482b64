"""From a recording's channels to the model's signals: mapping, units, alignment.

:func:`load_bench_test` is the one entry point: it reads a test's ``recording`` (see
:class:`campaign.plan.schema.Recording`), maps the file's channels to the model's signals,
converts them to per unit on the plan's bases (those of :mod:`campaign.plan.schema`), puts
the disturbance at the test's ``start_s`` and resamples everything onto the simulator's time
grid, so that a :class:`BenchTrace` (a :class:`~campaign.trace.Trace`) compares sample by
sample with a :class:`~campaign.simulator.SimulationResult`.
"""

from __future__ import annotations

import difflib
import hashlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import RecordingError
from ..model.hydraulics import G_M_S2
from ..plan.schema import Channel, Plan, Test
from ..procedures import drive
from ..signals import NAMES, recorded_units
from ..trace import Trace
from .align import find_departure, plan_grid, resample
from .recording import RawRecording, read_recording

ALLOWED_UNITS: dict[str, tuple[str, ...]] = {name: recorded_units(name) for name in NAMES}
"""The units each signal may be recorded in (converted to its per-unit base): its base's
(:attr:`campaign.signals.Base.recorded_in`)."""

_ALIASES = {
    "pu": "pu", "p.u.": "pu", "p.u": "pu", "pu.": "pu", "per unit": "pu", "perunit": "pu",
    "%": "%", "pct": "%", "percent": "%",
    "mw": "MW", "hz": "Hz", "mhz": "mHz",
    "mm": "mm", "m": "m",
    "m3/s": "m3/s", "m^3/s": "m3/s", "m³/s": "m3/s", "m3s": "m3/s", "cms": "m3/s",
    "kv": "kV", "v": "V", "s": "s",
    # physical units the plan language does not take, recognised to name them
    "kw": "kW", "w": "W", "mva": "MVA", "mvar": "Mvar", "a": "A", "ka": "kA", "rpm": "rpm",
    "deg": "deg", "rad": "rad", "bar": "bar", "kpa": "kPa", "ms": "ms", "min": "min",
}
_UNDECLARED = {"", "-", "--", "none", "n/a", "na", "?"}
BAR_PA = 1e5
WATER_KG_M3 = 1000.0
"""A head recorded as a pressure [bar] is ``p x 1e5 / (1000 x 9.81)`` m of water."""
DEPARTURE_K = 5.0
"""A disturbance is found where the injected signal departs by more than this many sigmas."""


def normalize_unit(text: str | None) -> str | None:
    """A declared unit in the plan's spelling (``'p.u.'`` -> ``'pu'``), None if undeclared.

    Raises
    ------
    ValueError
        If the unit is not recognised.
    """
    if text is None:
        return None
    key = text.strip().strip("[]()").strip()
    if key.lower() in _UNDECLARED:
        return None
    if key.lower() in _ALIASES:
        return _ALIASES[key.lower()]
    raise ValueError(f"unknown unit {text!r}")


def _converter(plan: Plan, signal: str, unit: str) -> Callable[[np.ndarray], np.ndarray]:
    u = plan.unit
    if unit == "pu":
        return lambda v: v
    if unit == "%":
        return lambda v: v / 100.0
    return {
        "MW": lambda v: v / u.rated_turbine_power_mw,
        "Hz": lambda v: v / u.rated_frequency_hz,
        "mHz": lambda v: v / (1000.0 * u.rated_frequency_hz),
        "mm": lambda v: u.stroke_pu(v),
        "m": lambda v: v / u.rated_net_head_m,
        "m3/s": lambda v: v / u.rated_flow_m3s,
        "bar": lambda v: v * BAR_PA / (WATER_KG_M3 * G_M_S2) / u.rated_net_head_m,
    }[unit]


def to_pu(plan: Plan, signal: str, unit: str, values: np.ndarray) -> np.ndarray:
    """A signal's values in ``unit`` converted to per unit on the plan's base.

    Power [MW] / ``rated_turbine_power_mw``; frequency deviation [Hz] /
    ``rated_frequency_hz`` ([mHz] / 1000 too); stroke [mm] by the 0 %/100 % calibration
    (``Unit.stroke_pu``); head [m] / ``rated_net_head_m`` (a pressure [bar] as metres of
    water first, ``p 1e5 / (1000 g)``); flow [m3/s] / ``rated_flow_m3s``; [%] / 100.

    Raises
    ------
    ValueError
        If the unit does not fit the signal (names the allowed units).
    """
    allowed = ALLOWED_UNITS[signal]
    if unit not in allowed:
        raise ValueError(
            f"unit {unit!r} does not fit {signal} (allowed: {', '.join(allowed)})"
        )
    return _converter(plan, signal, unit)(np.asarray(values, dtype=float))


@dataclass(frozen=True, kw_only=True)
class BenchTrace(Trace):
    """One test as recorded on the bench, on the simulator's time grid: a
    :class:`~campaign.trace.Trace` with where it was read from.

    Attributes
    ----------
    test_number : int
    time_s : ndarray
        ``arange(n) / sample_rate_hz`` over ``[0, duration_s]`` [s], the disturbance at
        ``start_s``: the simulator's grid.
    signals : dict of ndarray
        The recorded signals by their bench names (keys of :data:`campaign.plan.SIGNALS`),
        per unit on the plan's bases; a signal not recorded is absent.
    start_s : float
        Time of the disturbance [s].
    source : Path
        The recording file.
    sha256 : str
        SHA-256 of the file (of the ``.cfg`` then the ``.dat`` for a COMTRADE pair).
    disturbance_time_in_file_s : float
        Where the disturbance is on the file's own time [s].
    recorded_rate_hz : float
        The file's own sample rate (of its median step) [Hz], before the resampling.
    notes : list of str
        How the file was read, aligned and converted.
    """

    source: Path
    sha256: str
    disturbance_time_in_file_s: float
    recorded_rate_hz: float | None = None


def _sha256(raw: RawRecording) -> str:
    h = hashlib.sha256()
    files = [raw.path]
    if raw.format == "comtrade" and raw.path.suffix.lower() == ".cfg":
        from .comtrade import comtrade_files

        files = [f for f in comtrade_files(raw.path) if f is not None]
    for f in files:
        with open(f, "rb") as fh:
            for block in iter(lambda fh=fh: fh.read(1 << 20), b""):
                h.update(block)
    return h.hexdigest()


def injected_signal(test: Test) -> str:
    """The signal that carries a test's disturbance: where to find its instant (that of what
    it drives, :attr:`campaign.procedures.Drive.injected`)."""
    return drive(test.disturbance).injected


def _channel_values(path: Path, raw: RawRecording, plan: Plan, signal: str, ch: Channel,
                    notes: list[str]) -> np.ndarray:
    where = f"{path}: channel {ch.name!r} ({signal})"
    if ch.unit not in ALLOWED_UNITS[signal]:
        raise RecordingError(
            f"{where}: unit {ch.unit!r} does not fit {signal} "
            f"(allowed: {', '.join(ALLOWED_UNITS[signal])})"
        )
    declared = raw.units.get(ch.name)
    converted = ch.scale != 1.0 or ch.offset != 0.0
    try:
        file_unit = normalize_unit(declared)
    except ValueError:
        if not converted:
            raise RecordingError(
                f"{where}: unknown unit {declared!r} in the file (the plan says {ch.unit}; "
                f"known: {', '.join(sorted(set(_ALIASES.values())))})"
            ) from None
        notes.append(f"{signal}: the file's unit {declared!r} for {ch.name!r} is scaled by the "
                     f"plan to {ch.unit}")
        file_unit = None
    if file_unit is not None and file_unit != ch.unit:
        if not converted:
            raise RecordingError(
                f"{where}: the file says {declared!r}, the plan says {ch.unit!r} "
                f"(fix the recording's unit, or give a scale)"
            )
        notes.append(f"{signal}: {ch.name!r} in {file_unit} scaled by {ch.scale:g} "
                     f"(+{ch.offset:g}) to {ch.unit}")
    v = raw.channels[ch.name]
    if ch.minus is not None:
        try:
            other = normalize_unit(raw.units.get(ch.minus))
        except ValueError:
            other = None
        if other is not None and file_unit is not None and other != file_unit:
            raise RecordingError(
                f"{where}: minus {ch.minus!r} is in {other}, {ch.name!r} in {file_unit}; "
                "expected two channels in the same unit"
            )
        v = v - raw.channels[ch.minus]
        notes.append(f"{signal}: {ch.name!r} less {ch.minus!r}")
    bad = np.flatnonzero(~np.isfinite(v))
    if bad.size:
        raise RecordingError(
            f"{where}: {bad.size} sample(s) are NaN or infinite, the first at "
            f"t = {raw.time_s[bad[0]]:.6g} s (sample {bad[0] + 1})"
            + (f", the last at t = {raw.time_s[bad[-1]]:.6g} s" if bad.size > 1 else "")
        )
    pu = to_pu(plan, signal, ch.unit, v * ch.scale + ch.offset)
    if signal == "freq_dev" and abs(float(np.median(pu))) > 0.5:
        notes.append(
            f"freq_dev: {ch.name!r} reads as an absolute frequency (median "
            f"{float(np.median(pu)):.4g} pu): deviation = value - 1 pu"
        )
        pu = pu - 1.0
    return pu


CLIPPED_SIGNALS = ("freq_dev",)
"""Signals whose transducer's narrow range an operating record may clip (a speed sensor of
370-380 rpm reads 370 at standstill): a note says where, within a play-back's window."""


CLIPPED_MIN_S = 10.0
"""A signal at its limit this long [s] is clipped, not passing through its extreme."""


def _clipping_notes(aligned_s, values: dict, rec, duration_s: float,
                    rate_hz: float) -> list[str]:
    from ..analysis.operating import clipped_stretches

    out = []
    inside = (aligned_s >= 0) & (aligned_s <= duration_s)
    for signal in CLIPPED_SIGNALS:
        if signal not in values or inside.sum() < 10:
            continue
        t = aligned_s[inside]
        # the limits are the whole file's: a window may hold only one of them
        runs = [r for r in clipped_stretches(
                    values[signal], min_samples=max(5, int(CLIPPED_MIN_S * rate_hz)))
                if aligned_s[r.last_index] >= 0 and aligned_s[r.first_index] <= duration_s]
        for r in runs:
            a, b = max(aligned_s[r.first_index], t[0]), min(aligned_s[r.last_index], t[-1])
            out.append(f"{signal}: {rec.channels[signal].name!r} sits at the limit "
                       f"{r.level:.6g} pu of its range from {_fmt(a)} s to {_fmt(b)} s of the "
                       "test (a clipped sensor: it measures nothing there)")
    return out


def _fmt(x: float) -> str:
    return f"{round(x, 2):g}"


def load_bench_test(plan: Plan, test: Test, plan_dir) -> BenchTrace:
    """Read, map, convert and align a test's bench recording onto the simulator's grid.

    Parameters
    ----------
    plan : Plan
        The campaign (its per-unit bases and ``simulation.sample_rate_hz``).
    test : Test
        The test; its ``recording`` names the file (relative to ``plan_dir``), the channel of
        each signal with its unit, scale and offset, and optionally the time channel and
        the disturbance time in the file.
    plan_dir : str or Path
        Folder of the plan file.

    Returns
    -------
    BenchTrace

    Notes
    -----
    Each channel becomes ``value * scale + offset`` in its unit, then per unit (see
    :func:`to_pu`). The disturbance instant in the file is ``recording.disturbance_time_s``,
    else the COMTRADE trigger (when within the record, after its first sample; otherwise a
    note says where the trigger is and that it was not used), else the first departure of the
    injected signal (``freq_dev`` in open loop, ``gate`` for a gate ramp, ``Sim_pelec`` in
    closed loop) from its initial level by more than 5 sigmas of its noise (median and MAD
    of the first seconds; :func:`~campaign.bench.align.find_departure`). The file's time then
    becomes ``t - t_disturbance + start_s`` and every signal is interpolated linearly onto
    ``arange(n) / sample_rate_hz``, ``n = floor(duration_s * rate) + 1``.

    Raises
    ------
    RecordingError
        One line naming the file and the channel: no recording, file or channel missing
        (with the channels that exist), a unit that does not fit the signal or contradicts
        the file's, NaNs, a disturbance that cannot be found, a recording that does not
        cover the test after alignment; and every error of :func:`read_recording`.
    """
    rec = test.recording
    if rec is None:
        raise RecordingError(f"test #{test.number} has no recording in the plan")
    path = Path(plan_dir) / rec.file
    names = [n for ch in rec.channels.values() for n in (ch.name, ch.minus) if n is not None]
    raw = read_recording(path, rec.format, rec.time_channel, names, rec.encoding)
    notes = [f"read {path.name}: " + "; ".join(raw.notes)] if raw.notes else []

    missing = [(s, name) for s, ch in rec.channels.items() for name in (ch.name, ch.minus)
               if name is not None and name not in raw.channels]
    if missing:
        names = list(raw.channels)
        hints = []
        for _, name in missing:
            close = difflib.get_close_matches(name, names, n=1)
            if close:
                hints.append(f"{name!r} -> {close[0]!r}?")
        raise RecordingError(
            f"{path}: channel{'s' if len(missing) > 1 else ''} "
            + ", ".join(f"{name!r} ({s})" for s, name in missing)
            + f" not found; the file has: {', '.join(names)}"
            + (f" (did you mean {'; '.join(hints)})" if hints else "")
            + (f" (names read as {raw.encoding}, the file is not UTF-8: give the recording's "
               f"encoding if they look garbled)" if raw.encoding not in (None, "utf-8") else "")
        )
    values = {s: _channel_values(path, raw, plan, s, ch, notes) for s, ch in rec.channels.items()}

    # the disturbance instant on the file's time
    t = raw.time_s
    step = float(np.median(np.diff(t)))
    file_rate_hz = 1.0 / step
    if not test.filter_cutoff_hz < file_rate_hz / 2:
        raise RecordingError(
            f"{path}: test #{test.number}'s filter_cutoff_hz {test.filter_cutoff_hz:g} Hz is not "
            f"below the recording's own Nyquist frequency ({file_rate_hz:.6g} Hz -> fs/2 = "
            f"{file_rate_hz / 2:.6g} Hz); expected a cut-off below {file_rate_hz / 2:.6g} Hz"
        )
    if rec.window_start_s is not None:
        t_dist = float(rec.window_start_s) + test.start_s
        notes.append(f"the test's window starts at {rec.window_start_s:.6g} s in the file, its "
                     f"disturbance at {t_dist:.6g} s (declared)")
    elif rec.disturbance_time_s is not None:
        t_dist = float(rec.disturbance_time_s)
        notes.append(f"disturbance at {t_dist:.6g} s in the file (declared)")
    elif raw.trigger_time_s is not None and t[0] + 0.5 * step < raw.trigger_time_s < t[-1]:
        t_dist = float(raw.trigger_time_s)
        notes.append(f"disturbance at {t_dist:.6g} s in the file (COMTRADE trigger)")
    else:
        if raw.trigger_time_s is not None:
            where = ("before the record's first sample" if raw.trigger_time_s < t[0] - 0.5 * step
                     else "at the record's first sample" if raw.trigger_time_s <= t[0] + 0.5 * step
                     else "after the record's last sample")
            notes.append(
                f"COMTRADE trigger at {raw.trigger_time_s:.6g} s in the file, {where} "
                f"({t[0]:.6g} s to {t[-1]:.6g} s): not the disturbance instant"
            )
        signal = injected_signal(test)
        if signal not in values:
            raise RecordingError(
                f"{path}: cannot find the disturbance instant of test #{test.number}: its "
                f"injected signal {signal} is not among the recording's channels "
                f"({', '.join(values) or 'none'}); map it or give the recording's "
                f"disturbance_time_s"
            )
        if test.start_s <= 0:
            raise RecordingError(
                f"{path}: test #{test.number} starts with its disturbance (start_s = 0): no "
                f"initial level to find it from; give the recording's disturbance_time_s"
            )
        dep = find_departure(t, values[signal], baseline_s=min(5.0, 0.8 * test.start_s),
                             k=DEPARTURE_K)
        if dep is None:
            raise RecordingError(
                f"{path}: channel {rec.channels[signal].name!r} ({signal}) never departs from its "
                f"initial level by more than {DEPARTURE_K:g} sigmas: cannot find the disturbance "
                f"of test #{test.number}; give the recording's disturbance_time_s"
            )
        t_dist = dep.time_s
        notes.append(
            f"disturbance at {t_dist:.6g} s in the file, found where {signal} leaves its initial "
            f"level {dep.level:.6g} pu by more than {dep.threshold:.3g} pu "
            f"({DEPARTURE_K:g} x noise {dep.noise:.3g} pu)"
            + (" instead of the COMTRADE trigger" if raw.trigger_time_s is not None else "")
        )

    aligned = t - t_dist + test.start_s
    tol = 0.5 * step + 1e-9
    if aligned[0] > tol:
        raise RecordingError(
            f"{path}: the recording starts {_fmt(aligned[0])} s after the record start of test "
            f"#{test.number}: the disturbance is {_fmt(t_dist - t[0])} s into the file, the test "
            f"puts it at {test.start_s:g} s"
        )
    if aligned[-1] < test.duration_s - tol:
        raise RecordingError(
            f"{path}: the recording lasts {_fmt(aligned[-1])} s after alignment, test "
            f"#{test.number} needs {test.duration_s:g} s"
        )
    if test.disturbance.kind == "playback":  # a designed test's levels are flat by design
        notes += _clipping_notes(aligned, values, rec, test.duration_s, file_rate_hz)
    rate = plan.simulation.sample_rate_hz
    grid = plan_grid(test.duration_s, rate)
    signals = {s: resample(aligned, v, grid) for s, v in values.items()}
    notes.append(f"resampled linearly from {1.0 / step:.6g} Hz onto {rate:g} Hz")
    if rec.averaging_s is not None:
        notes.append(f"each sample the mean over the {rec.averaging_s:g} s before it: the "
                     "model is averaged so before it is compared")
    return BenchTrace(
        test_number=test.number,
        time_s=grid,
        signals=signals,
        start_s=test.start_s,
        source=path,
        sha256=_sha256(raw),
        disturbance_time_in_file_s=t_dist,
        recorded_rate_hz=file_rate_hz,
        notes=notes,
    )
