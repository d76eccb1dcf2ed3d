"""What every injection type answers for itself, and the pieces several types share.

:class:`InjectionModel` is the base of the family: for the scene it is in, a type checks
itself against the domain (:meth:`~InjectionModel.check`), fills in the amount not given
(:meth:`~InjectionModel.completed`), and says what particle volume it brings in, what local
volume fraction it makes and how fast its parcels enter; for the case, it gives the values its
template renders (:meth:`~InjectionModel.case_values`) from an :class:`InjectionSite` the case
writer hands it. The ``scene`` these methods take is a validated :class:`lptfoam.scene.Scene`
(this layer lies below the scene and never imports it).
"""

from __future__ import annotations

import math
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, Self

import numpy as np
from pydantic import Field, model_validator

from lptfoam.models.base import MPPIC, NonNegative, Positive, SubModel, Vec3, magnitude
from lptfoam.models.regions import Box, Cylinder

CLOSE_PACKING = 0.64
"""random close packing of monodisperse spheres: the largest volume fraction a scene may ask"""


@dataclass(frozen=True)
class InjectionSite:
    """What the case writer tells an injection about the case it is written into."""

    scene: Any
    particles_per_parcel: float
    particle_volume: float
    """volume of one particle of the mean diameter [m3]"""
    particle_mass: float
    """mass of one particle of the mean diameter [kg]"""
    names: Mapping[str, str]
    """the carrier's field names (``phi``, ``rho``, ...)"""
    collide: bool
    """resolved collisions: single-particle parcels are placed one diameter apart"""
    positions_file: str
    """the ``constant/`` file for parcel positions, if the injection writes any"""
    place: Callable[[Any, int, str, int, float], np.ndarray]
    """``place(region, n, arrangement, seed, min_distance)``: n parcel centres in the region
    (inside the mesh's cells on an imported mesh); ValueError names the injection"""


@dataclass(frozen=True)
class Injector:
    """An injection as the case writes it: its template values, the parcel positions it needs
    written (file name, points) and the cell zone a box domain must make (name, box)."""

    values: dict[str, Any]
    positions: tuple[str, np.ndarray] | None = None
    zone: tuple[str, Box] | None = None


class InjectionModel(SubModel):
    """Base of every injection type: one ``[[injection]]`` table, selected by its ``kind``."""

    family: ClassVar[str] = "injection"
    example_solver: ClassVar[str] = MPPIC

    @model_validator(mode="after")
    def _one_amount(self) -> InjectionModel:
        pairs = (("mass_flow_rate", "particle_rate"), ("volume_fraction", "particle_count"),
                 ("volume_fraction", "number_density"))  # fmt: skip
        for a, b in pairs:
            if a in type(self).model_fields and b in type(self).model_fields:
                given = [k for k in (a, b) if getattr(self, k) is not None]
                if len(given) != 1:
                    raise ValueError(f"give exactly one of '{a}' or '{b}'")
        return self

    @classmethod
    def scene_kind(cls) -> str:
        """The ``kind`` that selects this type in ``[[injection]]``."""
        return str(typing.get_args(cls.model_fields["kind"].annotation)[0])

    def check(self, scene: Any, i: int) -> None:
        """Refuse what ``scene`` cannot hold (ValueError naming ``injection[i].<field>``)."""

    def completed(self, scene: Any, i: int) -> Self:
        """This injection with the amount not given filled in (so every consumer sees both)."""
        return self

    def particle_volume(self, scene: Any) -> float:
        """Particle volume this injection brings in over the run [m3]."""
        raise NotImplementedError

    def local_volume_fraction(self, scene: Any) -> float:
        """Largest local particle volume fraction this injection produces [-]."""
        raise NotImplementedError

    def injection_speed(self) -> float:
        """Parcel speed at injection [m/s] (the advisor's reference velocity)."""
        return magnitude(self.velocity)  # type: ignore[attr-defined]

    def case_values(self, site: InjectionSite) -> Injector:
        """What the template renders beyond name, basis and size (mass_total, SOI, ...)."""
        raise NotImplementedError


def check_patch(scene: Any, where: str, name: str) -> None:
    dom = scene.domain
    names = {p.name for p in dom.patches}
    if name not in names:
        raise ValueError(
            f"{where}.patch: no patch named {name!r} (patches: {', '.join(sorted(names))})"
        )
    if dom.patch(name).kind == "empty":
        raise ValueError(f"{where}.patch: cannot inject through empty patch")


def check_region(scene: Any, where: str, region: Box | Cylinder) -> None:
    dom = scene.domain
    lo, hi = region.bounds
    axis = dom.contains(lo, hi)
    if axis is not None:
        raise ValueError(
            f"{where}.region: must lie inside the domain "
            f"[{dom.lower}, {dom.upper}] (axis {'xyz'[axis]})"
        )
    if dom.imported and dom.region_volume(region) <= 0:
        raise ValueError(f"{where}.region: no part of it lies inside the mesh's cells")


def check_points(scene: Any, where: str, points: list[Vec3]) -> None:
    dom = scene.domain
    for p in points:
        outside = (
            not bool(dom.inside([p])[0])
            if dom.imported
            else dom.contains(p, p, tol=-1e-12) is not None
        )
        if outside:
            raise ValueError(f"{where}: injector position {p} lies outside the domain")


class ByRate:
    """A stream given by ``mass_flow_rate`` or ``particle_rate`` (mixed into its type)."""

    if TYPE_CHECKING:  # the fields of the types it is mixed into
        start: float
        duration: float | None
        mass_flow_rate: float | None
        particle_rate: float | None

        @property
        def velocity(self) -> Vec3: ...

        def model_copy(
            self, *, update: Mapping[str, Any] | None = None, deep: bool = False
        ) -> Self: ...

    def completed(self, scene: Any, i: int) -> Self:
        if self.mass_flow_rate is not None:
            return self
        assert self.particle_rate is not None
        m_p = scene.particles.mean_particle_volume * scene.particles.density
        return self.model_copy(update={"mass_flow_rate": self.particle_rate * m_p})

    def particle_volume(self, scene: Any) -> float:
        assert self.mass_flow_rate is not None
        duration = self.duration or max(scene.run.end_time - self.start, 0.0)
        return self.mass_flow_rate * duration / scene.particles.density

    def local_volume_fraction(self, scene: Any) -> float:
        """Particle volume flow / (speed x area), the area of :meth:`outflow_area`."""
        assert self.mass_flow_rate is not None
        q = self.mass_flow_rate / scene.particles.density
        speed = max(math.hypot(*self.velocity), 1e-9)
        return q / (speed * self.outflow_area(scene))

    def outflow_area(self, scene: Any) -> float:
        """The area the stream leaves through: one cell face (point sources)."""
        return float(scene.domain.min_cell_size**2)

    def case_values(self, site: InjectionSite) -> Injector:
        assert self.mass_flow_rate is not None
        duration = self.duration or max(site.scene.run.end_time - self.start, 1e-12)
        pps = self.mass_flow_rate / (site.particle_mass * site.particles_per_parcel)
        stream = {"soi": self.start, "duration": duration, "parcels_per_second": pps,
                  "mass_total": self.mass_flow_rate * duration}  # fmt: skip
        return Injector({**stream, **self.stream_values(pps, duration)})

    def stream_values(self, pps: float, duration: float) -> dict[str, Any]:
        """The type's own template values besides SOI, duration, rate and mass."""
        raise NotImplementedError


class TimedInjection(InjectionModel):
    start: NonNegative = Field(0.0, description="start of injection [s]")
    duration: Positive | None = Field(None, description="[s] (default: until end_time)")


class RatedInjection(ByRate, TimedInjection):
    mass_flow_rate: Positive | None = Field(None, description="particle mass flow rate [kg/s]")
    particle_rate: Positive | None = Field(
        None, description="particles injected per second, instead of mass_flow_rate [1/s]"
    )
