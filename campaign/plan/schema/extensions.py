"""Model extensions, all off by default."""

from __future__ import annotations

from pydantic import Field

from .base import _LAG_S, _Model


class ElasticWaterColumn(_Model):
    """Elastic penstock: the wave travels from the reservoir (or surge tank) to the turbine."""

    wave_travel_time_s: float = Field(
        ge=0.001, le=10, description="Wave travel time Te = L / a along the penstock [s]."
    )
    segments: int = Field(10, ge=2, le=64, description="Number of lumped segments.")


class SurgeTank(_Model):
    """Surge tank between a headrace tunnel and the penstock.

    With a surge chamber, the unit's ``water_starting_time_s`` is the penstock's (from the
    chamber to the turbine) and the chamber's level is the penstock's available head h_in.
    The tunnel's head loss is a part of the unit's ``head_loss_at_rated_flow_m`` (the measured
    gross-to-net loss), so the steady state is that of the plan without a tank.
    """

    # the physics is in the tunnel's water starting time and the tank's filling time, checked
    # with the unit's rated flow and head (Plan); the dimensions only need to be positive
    # (validation's surge-tank hypothesis writes a 1 m2 tunnel of the length its Tw needs)
    tunnel_length_m: float = Field(gt=0, le=1e10, description="Headrace tunnel length [m].")
    tunnel_area_m2: float = Field(gt=0, le=1e6, description="Headrace tunnel section [m2].")
    tank_area_m2: float = Field(gt=0, le=1e9, description="Surge chamber section [m2].")
    tunnel_head_loss_m: float = Field(
        0.0, ge=0, le=2000,
        description="Part of the head loss at rated flow that occurs in the tunnel [m].",
    )


class TailwaterRise(_Model):
    """Tailwater level rising with the turbine flow (lowers the net head)."""

    rise_m_per_m3s: float = Field(
        ge=0, le=1, description="Tailwater rise per flow change [m per m3/s]."
    )
    lag_s: float = Field(
        0.0, ge=0, le=3600, description="Time constant of the level's change [s]."
    )


class Extensions(_Model):
    """Model extensions, all off by default. Off, each is exactly the baseline model."""

    servo_dead_time_s: float = Field(
        0.0, ge=0, le=10, description="Dead time between the PID output and the servomotor [s]."
    )
    backlash_pu: float = Field(
        0.0, ge=0, le=0.5,
        description="Linkage backlash between servomotor and wicket gates [pu stroke].",
    )
    elastic_water_column: ElasticWaterColumn | None = None
    surge_tank: SurgeTank | None = None
    tailwater_rise: TailwaterRise | None = None
    power_transducer_lag_s: float = Field(
        0.0, description="Extra first-order lag of the recorded and fed-back power [s].", **_LAG_S
    )
    frequency_transducer_lag_s: float = Field(
        0.0, description="Extra first-order lag of the frequency signal into the governor [s].",
        **_LAG_S,
    )
