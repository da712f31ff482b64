"""Round trip of every writer (:mod:`campaign.export.formats`): write, read back with the
project's own reader, the same values to the printed precision; and the bases'
conversion (:mod:`campaign.export.bases`) both ways."""

from __future__ import annotations

import numpy as np
import pytest

from campaign.errors import CampaignError
from campaign.export import bases, formats
from campaign.export.models import HYGOV, WPIDHY


class Unit:
    rated_turbine_power_mw = 95.0
    rated_mva = 100.0


def values_of(model, seed):
    """Values inside the bounds with many digits (rounding shows), WPIDHY's G0 zero."""
    rng = np.random.default_rng(seed)
    v = np.array([p.lower + (p.upper - p.lower) * rng.uniform(0.1, 0.9) for p in model.params])
    if model is WPIDHY:
        v[model.index("G0")] = 0.0
        v[model.index("G1")], v[model.index("G2")] = 0.3141592653, 0.6180339887
    return v


CASES = [(HYGOV, "psse"), (HYGOV, "pslf"), (HYGOV, "cim"), (WPIDHY, "psse"),
         (WPIDHY, "cim")]


@pytest.mark.parametrize(("model", "program"), CASES, ids=lambda x: getattr(x, "name", x))
def test_round_trip(model, program, tmp_path):
    v = values_of(model, 7)
    written = bases.to_program(model, v, Unit, program)
    comments = ["a test -- with two dashes", "bases: see campaign.export.bases"]
    if program == "psse":
        text = formats.write_dyr(model, written, comments, bus=3, machine_id="2")
    elif program == "pslf":
        text = formats.write_dyd(model, written, comments, mwcap=95.0)
    else:
        text = formats.write_cim(model, written, comments, 95.0, "Unit 1", "seed")
    path = tmp_path / f"x{formats.EXTENSIONS[program]}"
    path.write_text(text)
    records = formats.read_file(path, program)
    assert len(records) == 1
    got = records[0]["values"]
    assert got == {k: formats.printed(x) for k, x in written.items()}
    back = bases.from_program(model, got, Unit, program)
    np.testing.assert_allclose(back, v, rtol=1e-5, atol=1e-12)
    if program == "psse":
        assert records[0]["bus"] == 3 and records[0]["id"] == "2"
    else:
        assert records[0]["mwcap" if program == "pslf" else "mwbase"] == 95.0


def test_psse_powers_are_on_the_machine_base():
    """At, Dturb (HYGOV) and the powers of WPIDHY x 95/100, REG x 100/95; gate, flow and times
    as they are."""
    hy = bases.to_program(HYGOV, values_of(HYGOV, 1), Unit, "psse")
    v = values_of(HYGOV, 1)
    assert hy["At"] == pytest.approx(0.95 * v[HYGOV.index("At")])
    assert hy["R"] == v[HYGOV.index("R")] and hy["TW"] == v[HYGOV.index("TW")]
    w = values_of(WPIDHY, 2)
    wp = bases.to_program(WPIDHY, w, Unit, "psse")
    assert wp["REG"] == pytest.approx(w[WPIDHY.index("REG")] / 0.95)
    assert wp["P3"] == pytest.approx(0.95 * w[WPIDHY.index("P3")])
    assert bases.to_program(HYGOV, v, Unit, "cim")["At"] == v[HYGOV.index("At")]


def test_dyr_reader_takes_other_records_and_multi_line_records():
    text = ("/ a comment line\n     1 'GENCLS' 1   3.0  0.0  / H D\n"
            "  7 'HYGOV' '1'  0.05 0.4 5 0.05 0.2 0.1\n 1 0 1.5 1.1 0 0.08 / the end\n")
    records = formats.read_dyr(text)
    assert [r["model"] for r in records] == ["GENCLS", "HYGOV"]
    assert records[0]["values"] == [3.0, 0.0]
    assert records[1]["values"]["qNL"] == 0.08 and records[1]["bus"] == 7
    with pytest.raises(CampaignError, match="HYGOV has 3 CONs; expected 12"):
        formats.read_dyr("1 'HYGOV' 1 0.05 0.4 5 /")


def test_numbers_are_written_without_float_noise():
    assert formats.number(74.99999999999994) == "75"
    assert formats.number(-0.0) == "0"
    assert formats.number(0.1 + 0.2) == "0.3"


def test_pslf_has_no_wpidhy():
    with pytest.raises(CampaignError, match="--format pslf: WPIDHY has no PSLF"):
        formats.write_dyd(WPIDHY, {}, [], 95.0)
