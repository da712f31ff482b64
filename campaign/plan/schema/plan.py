"""The plan itself: every section, and the checks across them."""

from __future__ import annotations

from pydantic import Field, model_validator

from ...model.hydraulics import G_M_S2, tank_filling_time_s
from .base import _Model
from .equipment import Bench, Governor, Grid, Island, Pss, Servo, Simulation
from .extensions import Extensions
from .tests import SteadyState, Test
from .unit import CampaignInfo, Unit


class Plan(_Model):
    """A whole test campaign."""

    campaign: CampaignInfo = Field(description="Title, plant, unit, engineer and test days.")
    unit: Unit = Field(description="Preparation data of the turbine model (section 3).")
    governor: Governor = Field(description="PID speed governor settings (Figure 5).")
    servo: Servo = Field(description="Gate servomotor chain (Figures 6-7).")
    island: Island = Field(default_factory=Island, description="Closed-loop island emulation.")
    grid: Grid = Field(default_factory=Grid, description="The grid the unit swings against.")
    pss: Pss | None = Field(None, description="PSS emulation (Figure 21, Table 2).")
    bench: Bench = Field(default_factory=Bench, description="The bench's power estimates.")
    simulation: Simulation = Field(default_factory=Simulation, description="Numerical settings.")
    extensions: Extensions = Field(default_factory=Extensions,
                                   description="Model extensions, all off by default.")
    steady_state: SteadyState = Field(default_factory=SteadyState,
                                      description="Steady-state monitoring points (section 6.2).")
    tests: list[Test] = Field(min_length=1, max_length=1000,
                              description="The numbered tests (section 6).")

    @model_validator(mode="after")
    def _check(self) -> Plan:
        u, sim = self.unit, self.simulation
        first: dict[int, int] = {}
        for i, t in enumerate(self.tests):
            if t.number in first:
                raise ValueError(
                    f"tests[{i}].number: test #{t.number} is repeated (also tests[{first[t.number]}]);"
                    " expected each test number once"
                )
            first[t.number] = i
        for i, t in enumerate(self.tests):
            if t.pss and self.pss is None:
                raise ValueError(
                    f"tests[{i}].pss: test #{t.number} has pss: true but the plan has no 'pss' "
                    "section; expected a 'pss' section (Table 2), or pss: false"
                )
            if t.day is not None and t.day > self.campaign.days:
                raise ValueError(
                    f"tests[{i}].day: test #{t.number} is on day {t.day} but campaign.days is "
                    f"{self.campaign.days}; expected a day from 1 to {self.campaign.days}"
                )
            problem = t.record_problem(sim.sample_rate_hz, sim.step_s)
            if problem is not None:
                key, text = problem
                raise ValueError(f"tests[{i}].{key}: test #{t.number}: {text}")
            op = t.operating_point
            if op.gross_head_m is not None:
                head_problem = u.check_gross_head(op.gross_head_m)
                if head_problem:
                    raise ValueError(
                        f"tests[{i}].operating_point.gross_head_m: test #{t.number}: {head_problem}"
                    )
            if abs(t.panel.delta_p0_mw) > u.rated_turbine_power_mw:
                raise ValueError(
                    f"tests[{i}].panel.delta_p0_mw: test #{t.number} changes the load reference "
                    f"by {t.panel.delta_p0_mw:g} MW, more than rated_turbine_power_mw "
                    f"({u.rated_turbine_power_mw:g} MW); expected at most the rated power either way"
                )
            d = t.disturbance
            if d.kind == "load_step" and op.power_mw is not None:
                after_mw = op.power_mw + d.amplitude_pu * u.rated_turbine_power_mw
                if after_mw <= 0:
                    raise ValueError(
                        f"tests[{i}].disturbance.amplitude_pu: test #{t.number}'s load step of "
                        f"{d.amplitude_pu:g} pu ({d.amplitude_pu * u.rated_turbine_power_mw:g} MW) "
                        f"from {op.power_mw:g} MW leaves the island a load of {after_mw:g} MW; "
                        "expected a step that leaves a positive load"
                    )
        if self.steady_state.gross_head_m is not None:
            head_problem = u.check_gross_head(self.steady_state.gross_head_m)
            if head_problem:
                raise ValueError(f"steady_state.gross_head_m: {head_problem}")
        ewc = self.extensions.elastic_water_column
        if ewc is not None:
            seg_s = ewc.wave_travel_time_s / ewc.segments
            if seg_s < 5 * sim.step_s:
                raise ValueError(
                    f"extensions.elastic_water_column.segments: {ewc.segments} segments of "
                    f"{seg_s:.4g} s travel time each are too fine for simulation.step_s "
                    f"{sim.step_s:g} s; expected a segment's travel time of at least "
                    f"5 steps ({5 * sim.step_s:g} s): fewer segments or a smaller step_s"
                )
        tank = self.extensions.surge_tank
        if tank is not None:
            if tank.tunnel_head_loss_m > u.head_loss_at_rated_flow_m:
                raise ValueError(
                    f"extensions.surge_tank.tunnel_head_loss_m: {tank.tunnel_head_loss_m:g} m is "
                    f"more than the unit's head_loss_at_rated_flow_m "
                    f"({u.head_loss_at_rated_flow_m:g} m); expected a part of it"
                )
            tw_tunnel = u.rated_flow_m3s * tank.tunnel_length_m / (
                G_M_S2 * u.rated_net_head_m * tank.tunnel_area_m2)
            if not 0.01 <= tw_tunnel <= 600:
                raise ValueError(
                    f"extensions.surge_tank.tunnel_length_m: the tunnel's {tank.tunnel_length_m:g} "
                    f"m of {tank.tunnel_area_m2:g} m2 give a water starting time of "
                    f"{tw_tunnel:.4g} s (Equation 1 at the unit's rated flow and head); expected "
                    "0.01 to 600 s"
                )
            filling_s = tank_filling_time_s(tank.tank_area_m2, u.rated_net_head_m,
                                            u.rated_flow_m3s)
            if not 1 <= filling_s <= 100_000:
                raise ValueError(
                    f"extensions.surge_tank.tank_area_m2: {tank.tank_area_m2:g} m2 gives a "
                    f"filling time A Hr / Qr of {filling_s:.4g} s at the unit's rated flow and "
                    "head; expected 1 to 100000 s"
                )
        tail = self.extensions.tailwater_rise
        if tail is not None and tail.rise_m_per_m3s * u.rated_flow_m3s > 0.5 * u.rated_net_head_m:
            raise ValueError(
                f"extensions.tailwater_rise.rise_m_per_m3s: {tail.rise_m_per_m3s:g} m per m3/s "
                f"raises the tailwater by {tail.rise_m_per_m3s * u.rated_flow_m3s:.4g} m at rated "
                f"flow; expected at most half the rated net head ({0.5 * u.rated_net_head_m:g} m)"
            )
        return self

    def test(self, number: int) -> Test:
        """The test numbered ``number``."""
        for t in self.tests:
            if t.number == number:
                return t
        raise KeyError(f"no test #{number} in the plan (tests: {[t.number for t in self.tests]})")
