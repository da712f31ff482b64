"""An independent reader loads the export: ANDES (CURENT, PyPI ``andes``) reads a one-machine
PSS/E ``.raw`` and the ``.dyr`` written by :func:`campaign.export.formats.write_dyr` (GENCLS
+ HYGOV), runs a load disturbance, and its mechanical power and gate agree with
``campaign``'s own HYGOV driven by ANDES's speed.

ANDES's ``.dyr`` parser (``andes/io/psse-dyr.yaml``) accepts, among the governors, GAST,
TGOV1, GGOV1, HYGOV, IEESGO and IEEEG1: no WPIDHY (nor any PID hydro governor), so the PID
model is checked against its block diagram instead (``test_models.py``). ANDES is not the
reference for the unit (the validated model is): it checks that the record is read as
written and that both implementations of HYGOV's block diagram agree.

Tolerance: 0.004 pu of the machine base on the mechanical power and the gate (ANDES
integrates with the implicit trapezoidal rule at 20 ms, campaign at 1 ms on ANDES's speed
samples, linearly interpolated); measured: about 0.001 pu.
"""

from __future__ import annotations

import numpy as np
import pytest

from campaign.export import bases, formats
from campaign.export.models import HYGOV
from campaign.export.simulate import governor_response

andes = pytest.importorskip("andes")

RAW = """\
0,   100.00,  33, 0, 1, 60.00     / one machine feeding a load (campaign export test)
ONE MACHINE ON ITS LOAD
HYGOV EXPORTED BY CAMPAIGN
     1,'GEN         ',  13.8000,3,   1,   1,   1,1.00000,   0.0000
     2,'LOAD        ',  13.8000,1,   1,   1,   1,1.00000,   0.0000
 0 /End of Bus data, Begin Load data
     2,'1 ',1,   1,   1,    75.000,     0.000,     0.000,     0.000,     0.000,     0.000,   1,1
     2,'2 ',1,   1,   1,     3.000,     0.000,     0.000,     0.000,     0.000,     0.000,   1,1
 0 /End of Load data, Begin Fixed shunt data
 0 /End of Fixed shunt data, Begin Generator data
     1,'1 ',    78.000,     0.000,   100.000,  -100.000,1.00000,     0,   100.000, 0.00000E+0, 2.50000E-1, 0.00000E+0, 0.00000E+0,1.00000,1,  100.0,   100.000,     0.000,   1,1.0000
 0 /End of Generator data, Begin Branch data
     1,      2,'1 ', 1.00000E-3, 1.00000E-2,   0.00000,    0.00,    0.00,    0.00,  0.00000,  0.00000,  0.00000,  0.00000,1,1,   0.00,   1,1.0000
 0 /End of Branch data, Begin Transformer data
 0 /End of Transformer data, Begin Area interchange data
 0 /End of Area interchange data, Begin Two-terminal dc line data
 0 /End of Two-terminal dc line data, Begin VSC dc line data
 0 /End of VSC dc line data, Begin Impedance correction table data
 0 /End of Impedance correction table data, Begin Multi-terminal dc line data
 0 /End of Multi-terminal dc line data, Begin Multi-section line data
 0 /End of Multi-section line data, Begin Zone data
 0 /End of Zone data, Begin Inter-area transfer data
 0 /End of Inter-area transfer data, Begin Owner data
 0 /End of Owner data, Begin FACTS device data
 0 /End of FACTS device data, Begin Switched shunt data
 0 /End of Switched shunt data, Begin GNE device data
 0 /End of GNE device data, Begin Induction machine data
 0 /End of Induction machine data
Q
"""

# HYGOV on the campaign's bases. r x Tr = 1: ANDES 2.0's HYGOV integrates the filtered error
# with a gain of 1 (its ``gtpos`` State has no time constant; its ``tr = r * Tr`` service is
# not used), where PSS/E's PI (1 + s Tr)/(r Tr s) has 1/(r Tr): the two agree only for
# r Tr = 1 (with r = 0.5, Tr = 5 they differ by 0.03 pu within 20 s). Dturb 0: campaign's
# open-loop turbine sees no speed.
VALUES = {"R": 0.05, "r": 0.4, "Tr": 2.5, "Tf": 0.05, "Tg": 0.2, "VELM": 0.2, "GMAX": 1.0,
          "GMIN": 0.0, "TW": 0.8, "At": 1.1, "Dturb": 0.0, "qNL": 0.08}
TOLERANCE_PU = 0.004


class _Unit:
    rated_turbine_power_mw = 95.0
    rated_mva = 100.0


def test_andes_reads_the_dyr_and_agrees(tmp_path):
    andes.config_logger(stream_level=40)
    values = [VALUES[p.name] for p in HYGOV.params]
    program = bases.to_program(HYGOV, values, _Unit, "psse")
    gencls = "     1 'GENCLS' 1   3.0  0.0  /\n"
    (tmp_path / "case.raw").write_text(RAW)
    (tmp_path / "case.dyr").write_text(gencls + formats.write_dyr(
        HYGOV, program, ["exported by campaign (test)"]))
    ss = andes.load(str(tmp_path / "case.raw"), addfile=str(tmp_path / "case.dyr"),
                    setup=False, no_output=True, default_config=True)
    assert ss.HYGOV.n == 1 and ss.GENCLS.n == 1
    ss.add("Toggle", {"model": "PQ", "dev": list(ss.PQ.idx.v)[1], "t": 1.0})  # 3 MW off
    ss.setup()
    # the record is read as written (machine base: At x 0.95)
    for name in ("R", "r", "Tr", "Tf", "Tg", "VELM", "At", "qNL"):
        attr = {"Dturb": "Dt"}.get(name, {"TW": "Tw"}.get(name, name))
        assert getattr(ss.HYGOV, attr).v[0] == pytest.approx(
            formats.printed(program[name]), rel=1e-9), name
    assert ss.PFlow.run()
    ss.TDS.config.tf = 20.0
    ss.TDS.config.tstep = 0.02
    ss.TDS.config.no_tqdm = 1
    assert ss.TDS.run()
    ts = ss.dae.ts
    t = np.asarray(ts.t)
    speed = ts.x[:, ss.GENCLS.omega.a[0]] - 1.0
    pout = ts.y[:, ss.HYGOV.pout.a[0]]  # machine base
    gate = ts.x[:, ss.HYGOV.LAG_y.a[0]]
    assert speed.max() > 0.002  # the disturbance moved the speed, the governor acted
    assert pout[0] - pout[-1] > 0.02
    # campaign's HYGOV driven by ANDES's speed, on the turbine base, back to the machine's
    mine = governor_response(HYGOV, values, t, speed, pout[0] * 100.0 / 95.0)
    assert np.max(np.abs(mine["pmec_pu"] * 0.95 - pout)) < TOLERANCE_PU
    assert np.max(np.abs(mine["gate_pu"] - gate)) < TOLERANCE_PU
