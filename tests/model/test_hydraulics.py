"""Pressurized conduits (campaign.model.hydraulics): Equations 1-4, surge tank, elastic column."""

import math

import pytest
from numpy.testing import assert_allclose

from campaign.model.hydraulics import (
    G_M_S2,
    elastic_first_resonance_hz,
    head_loss_coefficient_pu,
    rigid_column_dq_dt,
    surge_tank_period_s,
    tank_filling_time_s,
    water_starting_time_s,
)


def test_water_starting_time_of_example_conduits():
    # Equation 1: Tw = Qr / (g Hr) (30/60 + 180/38.5) = 170 x 5.175325 / 588.6 = 1.4947 s
    tw = water_starting_time_s(170.0, 60.0, [30.0, 180.0], [60.0, 38.5])
    assert_allclose(tw, 1.4947, atol=5e-5)
    assert_allclose(tw, 170.0 * (0.5 + 180.0 / 38.5) / (9.81 * 60.0), rtol=1e-14)


def test_water_starting_time_from_plan_conduits(example_plan):
    assert example_plan.unit.water_starting_time_s is None
    assert_allclose(example_plan.unit.tw_s, 1.4947, atol=5e-5)


def test_water_starting_time_rejects_mismatched_segments():
    with pytest.raises(ValueError, match="same, non-zero number of segments"):
        water_starting_time_s(170.0, 60.0, [30.0, 180.0], [60.0])
    with pytest.raises(ValueError, match="same, non-zero number of segments"):
        water_starting_time_s(170.0, 60.0, [], [])


def test_head_loss_coefficient_equation_3():
    # phi = J Qr^2 / Hr with the loss J Qr^2 = 2 m at rated flow, Hr = 60 m
    j = 2.0 / 170.0**2
    assert_allclose(head_loss_coefficient_pu(2.0, 60.0), j * 170.0**2 / 60.0, rtol=1e-14)
    assert_allclose(head_loss_coefficient_pu(2.0, 60.0), 1.0 / 30.0, rtol=1e-14)


def test_rigid_column_equation_4():
    # Tw dq/dt = h_in - h - phi q|q|
    assert_allclose(rigid_column_dq_dt(1.02, 0.95, 0.8, 1.5, 0.05), (1.02 - 0.95 - 0.032) / 1.5)
    # reverse flow: the loss opposes the flow
    assert_allclose(rigid_column_dq_dt(1.0, 1.0, -0.5, 2.0, 0.1), 0.025 / 2.0)
    # steady state: no acceleration when h = h_in - phi q^2
    assert_allclose(rigid_column_dq_dt(1.0, 1.0 - 0.02 * 0.81, 0.9, 1.2, 0.02), 0.0, atol=1e-15)


def test_surge_tank_period_formula():
    # 2 pi sqrt(L As / (g At)): 2000 m tunnel of 50 m2, 300 m2 chamber
    expected = 2.0 * math.pi * math.sqrt(2000.0 * 300.0 / (9.81 * 50.0))
    assert_allclose(surge_tank_period_s(2000.0, 50.0, 300.0), expected, rtol=1e-14)
    assert_allclose(expected, 219.75, atol=0.01)
    # a 4x larger chamber doubles the period
    assert_allclose(surge_tank_period_s(2000.0, 50.0, 1200.0), 2 * expected, rtol=1e-14)


def test_surge_tank_period_is_sqrt_of_tunnel_tw_times_tank_cs():
    # the kernel's tunnel Tw = Qr L / (g Hr At) and tank Cs = As Hr / Qr: T = 2 pi sqrt(Tw Cs)
    tw_tun = 170.0 * 2000.0 / (G_M_S2 * 60.0 * 50.0)
    cs = tank_filling_time_s(300.0, 60.0, 170.0)
    assert_allclose(2 * math.pi * math.sqrt(tw_tun * cs), surge_tank_period_s(2000.0, 50.0, 300.0))


def test_tank_filling_time():
    # Cs = As Hr / Qr = 300 x 60 / 170 s
    assert_allclose(tank_filling_time_s(300.0, 60.0, 170.0), 105.882352941, rtol=1e-10)


def test_elastic_first_resonance():
    assert_allclose(elastic_first_resonance_hz(0.25), 1.0, rtol=1e-15)
    assert_allclose(elastic_first_resonance_hz(0.1), 2.5, rtol=1e-15)
    # behind a rigid intake: cot x = r x; for r -> 0 the quarter wave, for a long intake the
    # Helmholtz-like limit x = 1/sqrt(r) (the intake's inertia on the pipe's compliance)
    assert_allclose(elastic_first_resonance_hz(0.25, 1e-9), 1.0, rtol=1e-6)
    x = 2 * math.pi * 0.25 * elastic_first_resonance_hz(0.25, 0.107)
    assert_allclose(math.cos(x), 0.107 * x * math.sin(x), atol=1e-12)
    assert_allclose(x, 1.4203, atol=1e-3)  # 0.904 of the quarter wave
    assert_allclose(2 * math.pi * 0.25 * elastic_first_resonance_hz(0.25, 400.0),
                    1 / math.sqrt(400.0), rtol=1e-3)
