"""Synthetic bench recordings: what the bench would record for a plan's test.

The project's simulator plays the unit; the recording gets what a real one has: sensor noise
in the channel's own unit, transducer offsets, quantisation, a record that starts before
the disturbance at an arbitrary file time, the bench's channel names and units (those the
test's ``recording`` entry declares). They make the example bench data and the validation's
tests, where a hidden effect is switched on in the plan that plays the unit.

``python -m campaign.bench.synthetic PLAN`` (re)writes the recordings a plan declares.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..plan.schema import Plan, Test
from ..simulator import simulate


@dataclass(frozen=True)
class SensorModel:
    """Noise, offset and resolution of the recorded channels, in per unit of their bases.

    ``noise_pu`` and ``offset_pu`` map a signal to the standard deviation of its white noise
    and to its constant offset; ``resolution_pu`` to its quantisation step.
    """

    noise_pu: dict = field(default_factory=lambda: {
        "gate": 2e-4, "pid_out": 2e-5, "TU_pelec": 1e-3, "TU_pmec": 1.5e-3,
        "head": 1e-3, "flow": 1e-3, "pss_dv": 1e-5,
    })
    offset_pu: dict = field(default_factory=lambda: {
        "gate": 6e-4, "TU_pelec": 1.1e-3, "TU_pmec": -0.8e-3,
    })
    resolution_pu: dict = field(default_factory=lambda: {"gate": 1e-4, "freq_dev": 1e-6})


QUIET = SensorModel(noise_pu={}, offset_pu={}, resolution_pu={})
"""No noise, no offset, no quantisation."""


def _from_pu(plan: Plan, signal: str, unit: str, values: np.ndarray) -> np.ndarray:
    """Per unit -> the recorded unit (the inverse of the importer's conversion)."""
    u = plan.unit
    if unit == "pu":
        return values
    if unit == "%":
        return 100.0 * values
    if unit == "MW":
        return values * u.rated_turbine_power_mw
    if unit == "Hz":
        return values * u.rated_frequency_hz
    if unit == "mHz":
        return values * u.rated_frequency_hz * 1000.0
    if unit == "mm":
        return u.stroke_mm(values)
    if unit == "m":
        return values * u.rated_net_head_m
    if unit == "m3/s":
        return values * u.rated_flow_m3s
    raise ValueError(f"no conversion of {signal} to {unit!r}")


def bench_recording(
    plan: Plan,
    test: Test,
    *,
    truth: Plan | None = None,
    sensors: SensorModel | None = None,
    seed: int = 0,
    pre_s: float = 3.0,
    post_s: float = 2.0,
    sample_rate_hz: float | None = None,
):
    """Record a test as the bench would, in the channels its ``recording`` entry declares.

    Parameters
    ----------
    plan : Plan
        The plan; ``test.recording`` gives the channel names and units.
    test : Test
    truth : Plan, optional
        The plan that plays the real unit (e.g. with a hidden extension); ``plan`` if absent.
    sensors : SensorModel, optional
        Noise and offsets (:class:`SensorModel` defaults; :data:`QUIET` for none).
    seed : int
        Seed of the noise.
    pre_s, post_s : float
        Extra record before the test's record and after it [s]: the recorder runs longer.
    sample_rate_hz : float, optional
        The recorder's rate; the plan's sample rate if absent.

    Returns
    -------
    time_s : ndarray
        The file's time [s] (the recorder's own origin).
    channels : dict of ndarray
        Channel name -> values in the declared unit (before the entry's scale and offset).
    units : dict of str
        Channel name -> unit.
    """
    rec = test.recording
    if rec is None:
        raise ValueError(f"test #{test.number} declares no recording")
    sensors = sensors or SensorModel()
    truth = truth or plan
    rng = np.random.default_rng(seed)
    longer = test.model_copy(update={"start_s": test.start_s + pre_s,
                                     "duration_s": test.duration_s + pre_s + post_s})
    rate = sample_rate_hz or plan.simulation.sample_rate_hz
    truth_sim = truth.model_copy(update={"simulation": truth.simulation.model_copy(
        update={"sample_rate_hz": rate})}) if rate != truth.simulation.sample_rate_hz else truth
    result = simulate(truth_sim, longer)
    n = result.time_s.size
    values = {}
    for signal in rec.channels:
        y = result.signals[signal].copy()
        values[signal] = y
    # sensor noise and offsets of the measured signals; the bench's computed signals
    # (Sim_pmec, Sim_pelec) inherit those of TU_pelec, as the bench computes them from it
    pelec_noise = rng.normal(0.0, sensors.noise_pu.get("TU_pelec", 0.0), n)
    pelec_offset = sensors.offset_pu.get("TU_pelec", 0.0)
    for signal, y in values.items():
        if signal in ("Sim_pmec",):
            y += pelec_noise + pelec_offset
        elif signal == "Sim_pelec":
            # TU_pelec at t = 0-, one noisy sample, plus the load disturbance
            y += pelec_noise[int(longer.start_s * rate) - 1] + pelec_offset
        elif signal == "TU_pelec":
            y += pelec_noise + pelec_offset
        else:
            y += rng.normal(0.0, sensors.noise_pu.get(signal, 0.0), n)
            y += sensors.offset_pu.get(signal, 0.0)
        step = sensors.resolution_pu.get(signal)
        if step:
            y[:] = np.round(y / step) * step
    channels, units = {}, {}
    for signal, ch in rec.channels.items():
        in_unit = _from_pu(plan, signal, ch.unit, values[signal])
        channels[ch.name] = (in_unit - ch.offset) / ch.scale
        units[ch.name] = ch.unit
    return result.time_s, channels, units


def write_recording(plan: Plan, test: Test, plan_dir: str | Path, **kwargs) -> list[Path]:
    """Write a test's recording where its ``recording.file`` says, in its format.

    CSV: ``;`` delimiter, decimal commas and a unit row (as a European bench exports);
    COMTRADE: 1999 BINARY with the trigger at the disturbance; MAT: v5, a time vector plus
    one vector per channel.
    """
    from .recording import format_of
    from .write import write_comtrade, write_csv, write_mat

    rec = test.recording
    path = Path(plan_dir) / rec.file
    path.parent.mkdir(parents=True, exist_ok=True)
    time_s, channels, units = bench_recording(plan, test, **kwargs)
    fmt = format_of(path, rec.format)
    time_name = rec.time_channel or "Time"
    if fmt == "csv":
        return [write_csv(path, time_s, channels, units, delimiter=";", decimal=",",
                          time_name=time_name, digits=7)]
    if fmt == "comtrade":
        pre = kwargs.get("pre_s", 3.0)
        cfg, dat = write_comtrade(path.with_suffix(".cfg"), time_s, channels, units,
                                  station_name=plan.campaign.plant.replace(",", " "),
                                  rev_year=1999, data_format="BINARY",
                                  trigger_time_s=test.start_s + pre,
                                  line_frequency_hz=plan.unit.rated_frequency_hz)
        return [cfg, dat]
    return [write_mat(path, time_s, channels, time_name=time_name)]


def write_plan_recordings(plan_path: str | Path, seed: int = 1) -> list[Path]:
    """Write every recording a plan declares (the example bench data)."""
    from ..plan import load_plan

    plan_path = Path(plan_path)
    plan = load_plan(plan_path)
    written = []
    for i, test in enumerate(plan.tests):
        if test.recording is not None:
            written += write_recording(plan, test, plan_path.parent, seed=seed + i)
    return written


if __name__ == "__main__":  # pragma: no cover
    for p in write_plan_recordings(sys.argv[1] if len(sys.argv) > 1 else "plans/example.yaml"):
        print(p)
