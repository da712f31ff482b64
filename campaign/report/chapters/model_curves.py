"""The model's curves the report draws beside the records: the plan's and the classical
model's of the closed loop tests (Figures 18-20), which are the validation's replays where
the run folder has them and simulations otherwise; the validation's overlays; and the
mechanical power estimated from the gate (Figures 14 and 17).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import CampaignError
from ...model.turbine import characteristics_from_plan
from ...results_io import from_json
from ...validation.records import Validation


def estimated_mechanical_power(plan, time_s, gate_pu, power_pu, start_s):
    """Mechanical power from the polynomial P(G) of the gate (Equation 10), with the offset
    that matches the measured power before the disturbance (Figures 14 and 17) [pu]."""
    ch = characteristics_from_plan(plan.unit)
    est = np.asarray(ch.power_at_rated_head_pu(np.asarray(gate_pu)), dtype=float)
    pre = np.asarray(time_s) < start_s
    if not pre.any():
        pre = np.zeros_like(est, dtype=bool)
        pre[0] = True
    offset = float(np.mean(np.asarray(power_pu)[pre]) - np.mean(est[pre]))
    return est + offset


OVERLAY_KEYS = ("measured", "plan", "extended", "classical")
"""The curves of a validation overlay (``validation/<N>.csv``, columns
``<signal>_<key>_pu``): the record, and its replays on the plan's model, the extended model
and the classical model."""


@dataclass(frozen=True)
class Overlay:
    """A test's validation overlay: ``time_s`` [s] and each curve by (signal, key) [pu]."""

    time_s: np.ndarray
    columns: dict[tuple[str, str], np.ndarray]


def read_overlay(path) -> Overlay:
    """Read a ``validation/<N>.csv`` as ``campaign validate`` writes it."""
    import pandas as pd

    table = pd.read_csv(path)
    columns = {}
    for name in table.columns:
        for key in OVERLAY_KEYS:
            if name.endswith(f"_{key}_pu"):
                columns[name[:-len(f"_{key}_pu")], key] = table[name].to_numpy()
                break
    return Overlay(table["time_s"].to_numpy(), columns)


@dataclass(frozen=True)
class Curves:
    """A model's curves of a test: ``time_s`` [s] and ``signals`` by name [pu]."""

    time_s: np.ndarray
    signals: dict[str, np.ndarray]


class ModelCurves:
    """The model's curves a run's closed loop tests are compared with, found once per test.

    Where the run folder has a validation of the test (``validation.json`` and its overlay
    ``validation/<N>.csv``), they are the validation's replays: the plan's model and the
    classical model driven by the recorded disturbance from the measured initial power, the
    curves the validation chapter shows too. Otherwise the test is simulated on both models
    with the plan's nominal disturbance.

    Attributes
    ----------
    validation : Validation or None
        The run's ``validation.json``, typed (None without a validation): the tests it
        replayed, and what the validation chapter shows.
    """

    def __init__(self, run):
        self.run = run
        self.validation: Validation | None = (
            None if run.validation is None else from_json(Validation, run.validation))
        self._closed_loop: dict[int, dict] = {}
        self._overlays: dict[int, Overlay | None] = {}

    def overlay(self, number: int) -> Overlay | None:
        """The validation's overlay of a test (None without a validation of the test, or
        when its overlay file is missing)."""
        if number not in self._overlays:
            v = self.validation
            path = self.run.path(f"validation/{number}.csv", "validation overlays")
            ok = v is not None and number in v.tests
            self._overlays[number] = read_overlay(path) if ok and path.is_file() else None
        return self._overlays[number]

    def closed_loop(self, test) -> dict[str, Curves]:
        """The plan's model (for a bench run) and the classical model of a closed loop test,
        by ``'model'`` and ``'classical'``; a model that cannot simulate the test is left
        out, and a replay has only the signals the validation wrote."""
        n = test.number
        if n not in self._closed_loop:
            overlay = self.overlay(n)
            self._closed_loop[n] = (self._replayed(overlay) if overlay is not None
                                    else self._simulate(test))
        return self._closed_loop[n]

    def _wanted(self) -> list[str]:
        # a simulation run's record is the plan's model itself
        return ["classical"] if self.run.source == "sim" else ["model", "classical"]

    def _replayed(self, overlay: Overlay) -> dict[str, Curves]:
        column = {"model": "plan", "classical": "classical"}
        out = {}
        for key in self._wanted():
            signals = {sig: values for (sig, k), values in overlay.columns.items()
                       if k == column[key]}
            if signals:
                out[key] = Curves(overlay.time_s, signals)
        return out

    def _simulate(self, test) -> dict[str, Curves]:
        from ...simulator import simulate

        turbine_model = {"model": None, "classical": "ieee"}
        out = {}
        for key in self._wanted():
            try:
                r = simulate(self.run.plan, test, turbine_model=turbine_model[key])
            except (CampaignError, ValueError):
                continue
            out[key] = Curves(r.time_s, r.signals)
        return out
