"""The plan itself: every section, and the checks across them."""

from __future__ import annotations

from pydantic import Field, model_validator

from .base import _Model
from .equipment import Bench, Governor, Grid, Island, Pss, Servo, Simulation
from .extensions import Extensions, check_extensions
from .tests import SteadyState, Test
from .unit import CampaignInfo, Unit
from .validation import Validation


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
    validation: Validation = Field(default_factory=Validation,
                                   description="Tolerances the validation judges the model "
                                   "against, and its search.")
    guesses: list[str] = Field(
        default_factory=list, max_length=200,
        description="The plan's values that are guesses, not data or settings, as "
        "section.key (governor.kp, unit.inertia_constant_s): the validation calibrates those "
        "it can fit and the report shows them as guesses.")

    @model_validator(mode="after")
    def _check(self) -> Plan:
        u, sim = self.unit, self.simulation
        sections = {name: f.annotation for name, f in type(self).model_fields.items()
                    if name not in ("tests", "guesses", "campaign")}
        for i, key in enumerate(self.guesses):
            section, _, name = key.partition(".")
            value = getattr(self, section, None) if section in sections else None
            if value is None or name not in type(value).model_fields:
                raise ValueError(
                    f"guesses[{i}]: {key!r} is not a value of the plan's sections; expected "
                    "section.key, such as governor.kp or unit.inertia_constant_s (of "
                    f"{', '.join(s for s in sections if getattr(self, s, None) is not None)})"
                )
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
        problem = check_extensions(self)
        if problem:
            raise ValueError(problem)
        return self

    def test(self, number: int) -> Test:
        """The test numbered ``number``."""
        for t in self.tests:
            if t.number == number:
                return t
        raise KeyError(f"no test #{number} in the plan (tests: {[t.number for t in self.tests]})")
