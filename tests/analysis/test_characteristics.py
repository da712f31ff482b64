import numpy as np
import pytest
from numpy.testing import assert_allclose

from campaign.analysis.characteristics import fit_characteristics, fit_polynomial

EQ8 = [0.0069, -0.5890, 1.8507, -0.2686]
EQ9 = [-1.0311, 1.5282, 0.5692, -0.0662]
EQ10 = [-1.3534, 1.5013, 1.1345, -0.2927]


def test_the_fit_on_points_of_equations_8_to_10_returns_their_coefficients():
    g = np.linspace(0.2, 1.0, 9)
    q = np.polyval(EQ8, g)
    fits = fit_characteristics(g, q, np.polyval(EQ10, g))
    assert_allclose(fits.flow_vs_stroke.coefficients, EQ8, atol=1e-10)
    assert_allclose(fits.power_vs_stroke.coefficients, EQ10, atol=1e-10)
    qq = np.linspace(0.1, 1.0, 9)
    assert_allclose(fit_polynomial(qq, np.polyval(EQ9, qq)).coefficients, EQ9, atol=1e-10)
    assert fits.flow_vs_stroke.rms_residual < 1e-12


def test_too_few_points():
    with pytest.raises(ValueError, match="needs at least 4 points"):
        fit_polynomial([0, 1, 2], [0, 1, 2])


def test_summary_of_the_example_refits_equations_8_and_10(example_plan):
    from campaign.analysis.characteristics import characteristics_summary

    s = characteristics_summary(example_plan)
    assert s["source"].startswith("steady_state")
    assert_allclose(s["fits"]["flow_vs_stroke"]["coefficients"], EQ8, atol=1e-9)
    assert_allclose(s["fits"]["power_vs_stroke"]["coefficients"], EQ10, atol=1e-9)
    assert s["classical"]["no_load_flow_pu"] == pytest.approx(0.094, abs=0.002)
