"""Injection models (``subModels.injectionModels.<name>``), one per ``[[injection]]`` table.

``kind`` selects the model:

=================  ========================  ==================================================
kind               OpenFOAM type             what it does
=================  ========================  ==================================================
fill               manualInjection           parcels placed at t = 0 in a box or a cylinder
patch              patchInjection            a stream through a patch at a given velocity
patch_flow_rate    patchFlowRateInjection    a stream carried in by the inlet flow
cone               coneInjection             point sources spraying into a cone
cone_nozzle        coneNozzleInjection       a nozzle (point, disc or moving point) spraying
cell_zone          cellZoneInjection         parcels placed at t = 0 in every cell of a zone
=================  ========================  ==================================================

How many particles: a fill gives ``volume_fraction`` or ``particle_count``; a stream gives
``mass_flow_rate`` [kg/s] or ``particle_rate`` [1/s]. The scene fills in the other one.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, ClassVar, Literal

from pydantic import Discriminator, Field, Tag, field_validator, model_validator

from lptfoam.models.base import (
    MPPIC,
    Angle,
    NonNegative,
    Positive,
    SubModel,
    Vec3,
    Word,
    finite_vec,
    nonzero_vec,
)


class Box(SubModel):
    """An axis-aligned box ``{ min = [...], max = [...] }``."""

    family: ClassVar[str] = "shape"
    of_type: ClassVar[str] = "box"
    min: Vec3 = Field(description="minimum corner [m]")
    max: Vec3 = Field(description="maximum corner [m]")

    @model_validator(mode="after")
    def _ordered(self) -> Box:
        finite_vec(self.min)
        finite_vec(self.max)
        if not all(a < b for a, b in zip(self.min, self.max, strict=True)):
            raise ValueError("every 'min' component must be below 'max'")
        return self

    @property
    def volume(self) -> float:
        return math.prod(b - a for a, b in zip(self.min, self.max, strict=True))

    @property
    def bounds(self) -> tuple[Vec3, Vec3]:
        return self.min, self.max


class Cylinder(SubModel):
    """A cylinder ``{ base = [...], tip = [...], radius = r }`` (axis from base to tip)."""

    family: ClassVar[str] = "shape"
    of_type: ClassVar[str] = "cylinder"
    base: Vec3 = Field(description="centre of one end face [m]")
    tip: Vec3 = Field(description="centre of the other end face [m]")
    radius: Positive = Field(description="radius [m]")

    @model_validator(mode="after")
    def _axis(self) -> Cylinder:
        finite_vec(self.base)
        finite_vec(self.tip)
        if self.length == 0:
            raise ValueError("'base' and 'tip' must differ")
        return self

    @property
    def axis(self) -> tuple[float, float, float]:
        d = [t - b for b, t in zip(self.base, self.tip, strict=True)]
        n = math.hypot(*d)
        return (d[0] / n, d[1] / n, d[2] / n)

    @property
    def length(self) -> float:
        return math.hypot(*(t - b for b, t in zip(self.base, self.tip, strict=True)))

    @property
    def volume(self) -> float:
        return math.pi * self.radius**2 * self.length

    @property
    def bounds(self) -> tuple[Vec3, Vec3]:
        lo, hi = [], []
        a = self.axis
        for k in range(3):
            ext = self.radius * math.sqrt(max(0.0, 1.0 - a[k] ** 2))
            lo.append(min(self.base[k], self.tip[k]) - ext)
            hi.append(max(self.base[k], self.tip[k]) + ext)
        return (lo[0], lo[1], lo[2]), (hi[0], hi[1], hi[2])


def _shape_tag(v: Any) -> str:
    if isinstance(v, dict):
        return "cylinder" if "radius" in v or "base" in v else "box"
    return "cylinder" if isinstance(v, Cylinder) else "box"


Region = Annotated[
    Annotated[Box, Tag("box")] | Annotated[Cylinder, Tag("cylinder")],
    Discriminator(_shape_tag),
]


class _Injection(SubModel):
    family: ClassVar[str] = "injection"
    example_solver: ClassVar[str] = MPPIC
    stream: ClassVar[bool] = True
    """parcels enter over time (rate given) rather than all at t = 0"""

    @model_validator(mode="after")
    def _one_amount(self) -> _Injection:
        pairs = (("mass_flow_rate", "particle_rate"), ("volume_fraction", "particle_count"),
                 ("volume_fraction", "number_density"))  # fmt: skip
        for a, b in pairs:
            if a in type(self).model_fields and b in type(self).model_fields:
                given = [k for k in (a, b) if getattr(self, k) is not None]
                if len(given) != 1:
                    raise ValueError(f"give exactly one of '{a}' or '{b}'")
        return self


class _Timed(_Injection):
    start: NonNegative = Field(0.0, description="start of injection [s]")
    duration: Positive | None = Field(None, description="[s] (default: until end_time)")


class _Rated(_Timed):
    mass_flow_rate: Positive | None = Field(None, description="particle mass flow rate [kg/s]")
    particle_rate: Positive | None = Field(
        None, description="particles injected per second, instead of mass_flow_rate [1/s]"
    )


class FillInjection(_Injection):
    """Parcels placed at t = 0 in a box or cylinder region at a target volume fraction."""

    of_type: ClassVar[str] = "manualInjection"
    summary: ClassVar[str] = "parcels at positions lptfoam generates (box or cylinder fill)"
    stream: ClassVar[bool] = False
    example: ClassVar[dict] = {}
    kind: Literal["fill"]
    region: Region = Field(
        description="box `{ min, max }` or cylinder `{ base, tip, radius }` to fill [m]"
    )
    volume_fraction: Annotated[float, Field(gt=0, le=0.64)] | None = Field(
        None,
        description="particle volume fraction in the region [-] (random close packing 0.64 max)",
    )
    particle_count: Annotated[int, Field(ge=1)] | None = Field(
        None, description="number of particles instead of volume_fraction [-]"
    )
    arrangement: Literal["random", "lattice"] = Field(
        "random", description="uniform random positions, or a regular lattice"
    )
    seed: Annotated[int, Field(ge=0)] = Field(1, description="random seed (reproducible fills)")
    velocity: Vec3 = Field((0.0, 0.0, 0.0), description="initial parcel velocity [m/s]")

    @field_validator("velocity")
    @classmethod
    def _fin(cls, v: Vec3) -> Vec3:
        return finite_vec(v)


class PatchInjection(_Injection):
    """Parcels injected through a patch at a particle mass flow rate."""

    of_type: ClassVar[str] = "patchInjection"
    summary: ClassVar[str] = "random positions on a patch, given velocity, steady rate"
    example: ClassVar[dict] = {"injection": [{
        "kind": "patch", "patch": "inlet", "mass_flow_rate": 2e-3, "velocity": [0, 0, 0.1],
    }]}  # fmt: skip
    kind: Literal["patch"]
    patch: Word = Field(description="name of the patch to inject through")
    mass_flow_rate: Positive | None = Field(None, description="particle mass flow rate [kg/s]")
    particle_rate: Positive | None = Field(
        None, description="particles injected per second, instead of mass_flow_rate [1/s]"
    )
    velocity: Vec3 = Field(description="parcel injection velocity [m/s]")
    start: NonNegative = Field(0.0, description="start of injection [s]")
    duration: Positive | None = Field(None, description="[s] (default: until end_time)")

    @field_validator("velocity")
    @classmethod
    def _fin(cls, v: Vec3) -> Vec3:
        return finite_vec(v)


class PatchFlowRateInjection(_Timed):
    """Parcels carried in by the carrier flow through a patch at a particle volume fraction."""

    of_type: ClassVar[str] = "patchFlowRateInjection"
    summary: ClassVar[str] = (
        "stream at the carrier's inflow rate; parcels take the carrier velocity"
    )
    example: ClassVar[dict] = {"injection": [{
        "kind": "patch_flow_rate", "patch": "inlet", "volume_fraction": 1e-2}]}  # fmt: skip
    kind: Literal["patch_flow_rate"]
    patch: Word = Field(description="inlet patch the carrier flows in through")
    volume_fraction: Annotated[float, Field(gt=0, le=0.64)] = Field(
        description="particle volume per carrier volume in the incoming stream [-]"
    )


class ConeInjection(_Rated):
    """Point injectors spraying parcels into a hollow cone."""

    of_type: ClassVar[str] = "coneInjection"
    summary: ClassVar[str] = "point injectors spraying into a cone at a fixed speed"
    example: ClassVar[dict] = {"injection": [{
        "kind": "cone", "position": [0.01, 0.01, 0.01], "direction": [0, 0, 1], "speed": 0.5,
        "theta_outer": 20.0, "mass_flow_rate": 2e-3}]}  # fmt: skip
    kind: Literal["cone"]
    position: Vec3 | None = Field(None, description="one injector position [m]")
    positions: list[Vec3] | None = Field(None, description="several injector positions [m]")
    direction: Vec3 = Field(description="cone axis (normalised by OpenFOAM) [-]")
    speed: Positive = Field(description="parcel speed [m/s]")
    theta_inner: Angle = Field(0.0, description="inner cone half-angle [deg]")
    theta_outer: Angle = Field(30.0, description="outer cone half-angle [deg]")

    @model_validator(mode="after")
    def _where(self) -> ConeInjection:
        if (self.position is None) == (self.positions is None):
            raise ValueError("give exactly one of 'position' or 'positions'")
        nonzero_vec(self.direction)
        if self.theta_inner > self.theta_outer:
            raise ValueError("'theta_inner' must not exceed 'theta_outer'")
        for p in self.points:
            finite_vec(p)
        return self

    @property
    def points(self) -> list[Vec3]:
        return [self.position] if self.position is not None else list(self.positions or [])

    @property
    def velocity(self) -> Vec3:
        d = self.direction
        n = math.hypot(*d)
        return (d[0] / n * self.speed, d[1] / n * self.speed, d[2] / n * self.speed)


class ConeNozzleInjection(_Rated):
    """A nozzle spraying into a cone: from a point, an annular disc or a moving point."""

    of_type: ClassVar[str] = "coneNozzleInjection"
    summary: ClassVar[str] = "nozzle (point/disc/movingPoint) with velocity, pressure or Cd flow"
    example: ClassVar[dict] = {"injection": [{
        "kind": "cone_nozzle", "position": [0.01, 0.01, 0.01], "direction": [0, 0, 1],
        "method": "disc", "outer_diameter": 4e-3, "inner_diameter": 0.0, "speed": 0.5,
        "theta_outer": 15.0, "mass_flow_rate": 2e-3}]}  # fmt: skip
    kind: Literal["cone_nozzle"]
    position: Vec3 = Field(description="nozzle centre [m]")
    direction: Vec3 = Field(description="spray axis [-]")
    method: Literal["point", "disc", "movingPoint"] = Field(
        "disc", description="inject from the point, the annulus, or a point moving at 'velocity'"
    )
    nozzle_velocity: Vec3 = Field(
        (0.0, 0.0, 0.0), description="movingPoint only: velocity of the nozzle [m/s]"
    )
    outer_diameter: Positive = Field(description="nozzle outer diameter [m]")
    inner_diameter: NonNegative = Field(0.0, description="nozzle inner diameter [m]")
    flow: Literal["constantVelocity", "pressureDrivenVelocity", "flowRateAndDischarge"] = Field(
        "constantVelocity", description="how the parcel speed is set"
    )
    speed: Positive | None = Field(None, description="constantVelocity: parcel speed [m/s]")
    injection_pressure: Positive | None = Field(
        None, description="pressureDrivenVelocity: injection pressure above ambient [Pa]"
    )
    discharge_coefficient: Annotated[float, Field(gt=0, le=1)] | None = Field(
        None, description="flowRateAndDischarge: nozzle discharge coefficient Cd [-]"
    )
    theta_inner: Angle = Field(0.0, description="inner cone half-angle [deg]")
    theta_outer: Angle = Field(30.0, description="outer cone half-angle [deg]")

    @model_validator(mode="after")
    def _consistent(self) -> ConeNozzleInjection:
        finite_vec(self.position)
        nonzero_vec(self.direction)
        if self.inner_diameter >= self.outer_diameter:
            raise ValueError("'inner_diameter' must be below 'outer_diameter'")
        if self.theta_inner > self.theta_outer:
            raise ValueError("'theta_inner' must not exceed 'theta_outer'")
        need = {"constantVelocity": "speed", "pressureDrivenVelocity": "injection_pressure",
                "flowRateAndDischarge": "discharge_coefficient"}[self.flow]  # fmt: skip
        if getattr(self, need) is None:
            raise ValueError(f"flow = {self.flow!r} needs '{need}'")
        return self

    @property
    def velocity(self) -> Vec3:
        """Nominal spray velocity (speed along the axis) for the advisor's numbers."""
        d = self.direction
        n = math.hypot(*d)
        s = self.speed or 1.0
        return (d[0] / n * s, d[1] / n * s, d[2] / n * s)


class CellZoneInjection(_Injection):
    """Parcels placed at t = 0 in every cell of a cell zone at a volume fraction."""

    of_type: ClassVar[str] = "cellZoneInjection"
    summary: ClassVar[str] = "parcels at t = 0 spread over the cells of a zone"
    stream: ClassVar[bool] = False
    example: ClassVar[dict] = {"injection": [{
        "kind": "cell_zone", "zone": "bed", "volume_fraction": 1e-3,
        "region": {"min": [0, 0, 0.02], "max": [0.02, 0.02, 0.04]}}]}  # fmt: skip
    kind: Literal["cell_zone"]
    zone: Word = Field(description="cell zone name (made from 'region' on a box domain)")
    region: Box | None = Field(
        None, description="box domains: the zone is the cells inside this box [m]"
    )
    volume_fraction: Annotated[float, Field(gt=0, le=0.64)] | None = Field(
        None, description="particle volume fraction in the zone [-]"
    )
    number_density: Positive | None = Field(
        None, description="particles per unit volume, instead of volume_fraction [1/m3]"
    )
    velocity: Vec3 = Field((0.0, 0.0, 0.0), description="initial parcel velocity [m/s]")


INJECTIONS: tuple[type[_Injection], ...] = (
    FillInjection, PatchInjection, PatchFlowRateInjection, ConeInjection, ConeNozzleInjection,
    CellZoneInjection,
)  # fmt: skip

Injection = Annotated[
    FillInjection
    | PatchInjection
    | PatchFlowRateInjection
    | ConeInjection
    | ConeNozzleInjection
    | CellZoneInjection,
    Field(discriminator="kind"),
]

KIND_TO_TYPE = {c.model_fields["kind"].annotation.__args__[0]: c.of_type for c in INJECTIONS}  # type: ignore[union-attr]


class ParcelBasis(SubModel):
    """``parcelBasisType``: how OpenFOAM decides the number of particles in a parcel."""

    family: ClassVar[str] = "parcelBasis"
    summary: ClassVar[str] = ""
    proof: ClassVar[str | None] = "parcelBasisType"


class FixedBasis(ParcelBasis):
    of_type: ClassVar[str] = "fixed"
    summary: ClassVar[str] = "every parcel holds particles_per_parcel particles (lptfoam default)"
    proof: ClassVar[str | None] = "Choosing nParticle to be a fixed value"
    example: ClassVar[dict] = {"model": {"parcel_basis": "fixed"}}


class MassBasis(ParcelBasis):
    of_type: ClassVar[str] = "mass"
    summary: ClassVar[str] = "parcels share the injected mass equally (massTotal is honoured)"
    proof: ClassVar[str | None] = "Current number of parcels"
    example: ClassVar[dict] = {"model": {"parcel_basis": "mass"}}


class NumberBasis(ParcelBasis):
    of_type: ClassVar[str] = "number"
    summary: ClassVar[str] = "parcels share the injected particle number equally"
    proof: ClassVar[str | None] = "Current number of parcels"
    example: ClassVar[dict] = {"model": {"parcel_basis": "number"}}


PARCEL_BASES = (FixedBasis, MassBasis, NumberBasis)
