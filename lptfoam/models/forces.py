"""Particle forces (``subModels.particleForces``).

Drag laws are chosen with ``[model] drag = "<name>"``; every other force is listed in
``[model] forces = [...]``, by name or as a table with its parameters::

    [model]
    drag = "nonSphereDrag"            # phi comes from particles.sphericity
    forces = ["gravity", "pressureGradient", { type = "virtualMass", cvm = 0.5 },
              { type = "TomiyamaLift", sigma = 0.072 }, "SaffmanMeiLiftForce"]
"""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal

from pydantic import BeforeValidator, Field

from lptfoam.models.base import COUPLED, DPM, ICO, Positive, SubModel, as_type_table


class _Force(SubModel):
    family: ClassVar[str] = "forces"
    interpolates: ClassVar[tuple[str, ...]] = ()
    """extra carrier quantities the force interpolates (solution.interpolationSchemes)"""


# ------------------------------------------------------------------------------- drag laws


class SphereDrag(_Force):
    of_type: ClassVar[str] = "sphereDrag"
    summary: ClassVar[str] = "Schiller-Naumann drag of a single sphere (Cd = 0.424 above Re 1000)"
    example: ClassVar[dict] = {"model": {"drag": "sphereDrag"}}
    example_solver: ClassVar[str] = ICO
    type: Literal["sphereDrag"] = "sphereDrag"


class NonSphereDrag(_Force):
    of_type: ClassVar[str] = "nonSphereDrag"
    summary: ClassVar[str] = "Haider-Levenspiel drag of a non-spherical particle"
    example: ClassVar[dict] = {"particles": {"sphericity": 0.8}, "model": {"drag": "nonSphereDrag"}}
    type: Literal["nonSphereDrag"] = "nonSphereDrag"
    phi: Annotated[float, Field(gt=0, le=1)] = Field(
        1.0, description="sphericity (from particles.sphericity) [-]"
    )


class WenYuDrag(_Force):
    of_type: ClassVar[str] = "WenYuDrag"
    solvers: ClassVar[frozenset[str]] = COUPLED
    summary: ClassVar[str] = "Schiller-Naumann with the Wen-Yu voidage correction alpha_c^-3.65"
    example: ClassVar[dict] = {"model": {"drag": "WenYuDrag"}}
    type: Literal["WenYuDrag"] = "WenYuDrag"


class ErgunWenYuDrag(_Force):
    of_type: ClassVar[str] = "ErgunWenYuDrag"
    solvers: ClassVar[frozenset[str]] = COUPLED
    summary: ClassVar[str] = "Ergun below alpha_c 0.8, Wen-Yu above (dense beds)"
    example: ClassVar[dict] = {"model": {"drag": "ErgunWenYuDrag"}}
    type: Literal["ErgunWenYuDrag"] = "ErgunWenYuDrag"


class PlessisMasliyahDrag(_Force):
    of_type: ClassVar[str] = "PlessisMasliyahDrag"
    solvers: ClassVar[frozenset[str]] = COUPLED
    summary: ClassVar[str] = "du Plessis-Masliyah drag for packed and fluidised beds"
    example: ClassVar[dict] = {"model": {"drag": "PlessisMasliyahDrag"}}
    type: Literal["PlessisMasliyahDrag"] = "PlessisMasliyahDrag"


DRAG_MODELS: tuple[type[_Force], ...] = (
    SphereDrag, NonSphereDrag, WenYuDrag, ErgunWenYuDrag, PlessisMasliyahDrag,
)  # fmt: skip

# ------------------------------------------------------------------------------ other forces


class Gravity(_Force):
    of_type: ClassVar[str] = "gravity"
    summary: ClassVar[str] = "gravity and buoyancy, (1 - rho_c/rho_p) g"
    example: ClassVar[dict] = {"model": {"forces": ["gravity"]}}
    type: Literal["gravity"]


class PressureGradient(_Force):
    of_type: ClassVar[str] = "pressureGradient"
    summary: ClassVar[str] = "force of the carrier's pressure gradient, rho_c V Du_c/Dt"
    example: ClassVar[dict] = {"model": {"forces": ["pressureGradient"]}}
    interpolates: ClassVar[tuple[str, ...]] = ("DUcDt",)
    type: Literal["pressureGradient"]


class VirtualMass(_Force):
    of_type: ClassVar[str] = "virtualMass"
    summary: ClassVar[str] = "added mass of the displaced carrier (includes the pressure gradient)"
    example: ClassVar[dict] = {"model": {"forces": [{"type": "virtualMass", "cvm": 0.5}]}}
    interpolates: ClassVar[tuple[str, ...]] = ("DUcDt",)
    type: Literal["virtualMass"]
    cvm: Annotated[float, Field(gt=0, le=2)] = Field(
        0.5, description="virtual-mass coefficient (0.5 for a sphere) [-]"
    )


class SaffmanMeiLift(_Force):
    of_type: ClassVar[str] = "SaffmanMeiLiftForce"
    summary: ClassVar[str] = "shear lift on a sphere (Saffman 1965 with the Mei 1992 correction)"
    example: ClassVar[dict] = {"model": {"forces": ["SaffmanMeiLiftForce"]}}
    example_solver: ClassVar[str] = DPM
    interpolates: ClassVar[tuple[str, ...]] = ("curlUcDt",)
    type: Literal["SaffmanMeiLiftForce"]


class TomiyamaLift(_Force):
    of_type: ClassVar[str] = "TomiyamaLift"
    summary: ClassVar[str] = "lift on a deformable bubble or drop (Tomiyama et al. 2002)"
    example: ClassVar[dict] = {"model": {"forces": [{"type": "TomiyamaLift", "sigma": 0.072}]}}
    interpolates: ClassVar[tuple[str, ...]] = ("curlUcDt",)
    type: Literal["TomiyamaLift"]
    sigma: Positive = Field(0.072, description="surface tension of the particle interface [N/m]")


EXTRA_FORCES: tuple[type[_Force], ...] = (
    Gravity, PressureGradient, VirtualMass, SaffmanMeiLift, TomiyamaLift,
)  # fmt: skip

Force = Annotated[
    Annotated[
        Gravity | PressureGradient | VirtualMass | SaffmanMeiLift | TomiyamaLift,
        Field(discriminator="type"),
    ],
    BeforeValidator(as_type_table),
]
"""A force in ``[model] forces``: a name, or a table with ``type`` and parameters."""

FORCE_CLASSES: dict[str, type[_Force]] = {c.of_type: c for c in (*DRAG_MODELS, *EXTRA_FORCES)}


def make_force(name: str, **params: object) -> _Force:
    """A force object from its OpenFOAM name (parameters at their defaults unless given)."""
    return FORCE_CLASSES[name].model_validate({"type": name, **params})
