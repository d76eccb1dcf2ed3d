"""The scene: a validated, SI-unit description of a particle-laden flow.

A scene is read from TOML (:func:`load_scene`) and validated in one place. Every error names the
field (``injection[0].volume_fraction``), says what is allowed and, for unknown keys, suggests the
nearest valid one. Nothing downstream re-validates user input: the :class:`Scene` it returns is the
only input of the advisor and the case writer.
"""

from __future__ import annotations

import difflib
import math
import tomllib
import types
import typing
from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

FACES = ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")
WORD_PATTERN = r"^[A-Za-z][A-Za-z0-9_]*$"
NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.-]*$"

Face = Literal["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"]
Word = Annotated[str, Field(pattern=WORD_PATTERN, max_length=64)]
Vec3 = tuple[float, float, float]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Fraction01 = Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)]

SOLVERS = ("MPPICFoam", "DPMFoam", "icoUncoupledKinematicParcelFoam")
DRAG_LAWS = (
    "sphereDrag",
    "WenYuDrag",
    "ErgunWenYuDrag",
    "PlessisMasliyahDrag",
    "nonSphereDrag",
)
RAS_MODELS = ("kEpsilon", "kOmegaSST", "realizableKE")


class SceneError(ValueError):
    """A scene that cannot be used; ``problems`` lists ``(field, message)`` pairs."""

    def __init__(self, source: str, problems: list[tuple[str, str]]):
        self.source = source
        self.problems = problems
        lines = [f"{source}: invalid scene ({len(problems)} problem(s))"]
        lines += [f"  {loc}: {msg}" for loc, msg in problems]
        super().__init__("\n".join(lines))


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def _finite_vec(v: Vec3) -> Vec3:
    if not all(math.isfinite(c) for c in v):
        raise ValueError("components must be finite numbers")
    return v


class Patch(_Strict):
    """A named boundary patch made of one or more faces of the box."""

    name: Word = Field(description="patch name (an OpenFOAM word)")
    faces: list[Face] = Field(min_length=1, description="box faces forming this patch")
    kind: Literal["wall", "inlet", "outlet", "symmetry", "empty"] = Field(
        description="boundary kind"
    )
    velocity: Vec3 | None = Field(None, description="inlet fluid velocity [m/s] (inlets only)")
    particles: Literal["rebound", "stick", "escape"] | None = Field(
        None, description="what a parcel does on hitting the patch (default by kind)"
    )
    e: Fraction01 = Field(1.0, description="normal restitution coefficient for rebound [-]")
    mu: NonNegative = Field(0.0, description="tangential friction coefficient for rebound [-]")

    @model_validator(mode="after")
    def _check_kind(self) -> Patch:
        if self.kind == "inlet" and self.velocity is None:
            raise ValueError("an inlet needs 'velocity' (m/s vector)")
        if self.kind != "inlet" and self.velocity is not None:
            raise ValueError("'velocity' is only allowed on inlets")
        if self.velocity is not None:
            _finite_vec(self.velocity)
        if self.kind == "empty" and self.particles is not None:
            raise ValueError("'particles' is meaningless on an empty (2-D) patch")
        return self

    @property
    def particle_interaction(self) -> str:
        if self.particles is not None:
            return self.particles
        return "escape" if self.kind in ("inlet", "outlet") else "rebound"


class Domain(_Strict):
    """An axis-aligned box meshed by blockMesh."""

    size: tuple[Positive, Positive, Positive] = Field(description="box edge lengths [m]")
    origin: Vec3 = Field((0.0, 0.0, 0.0), description="minimum corner [m]")
    cells: tuple[
        Annotated[int, Field(ge=1, le=2000)],
        Annotated[int, Field(ge=1, le=2000)],
        Annotated[int, Field(ge=1, le=2000)],
    ] = Field(description="cells along x, y, z")
    patches: list[Patch] = Field(min_length=1, description="see [[domain.patches]]")

    @field_validator("origin")
    @classmethod
    def _finite_origin(cls, v: Vec3) -> Vec3:
        return _finite_vec(v)

    @model_validator(mode="after")
    def _check_patches(self) -> Domain:
        seen: dict[str, str] = {}
        names: set[str] = set()
        for p in self.patches:
            if p.name in names:
                raise ValueError(f"patch name {p.name!r} used twice")
            names.add(p.name)
            for f in p.faces:
                if f in seen:
                    raise ValueError(f"face {f} is in both patch {seen[f]!r} and {p.name!r}")
                seen[f] = p.name
        missing = [f for f in FACES if f not in seen]
        if missing:
            raise ValueError(f"faces {', '.join(missing)} belong to no patch; every face needs one")
        n_cells = self.cells[0] * self.cells[1] * self.cells[2]
        if n_cells > 2_000_000:
            raise ValueError(f"{n_cells} cells: at most 2,000,000 allowed")
        for p in self.patches:
            if p.kind == "empty":
                axes = {f[0] for f in p.faces}
                for ax in axes:
                    i = "xyz".index(ax)
                    if self.cells[i] != 1:
                        raise ValueError(
                            f"empty patch {p.name!r}: a 2-D direction must have 1 cell "
                            f"(cells[{i}] = {self.cells[i]})"
                        )
                    if not {f"{ax}min", f"{ax}max"} <= set(p.faces):
                        raise ValueError(
                            f"empty patch {p.name!r} must hold both {ax}min and {ax}max"
                        )
        return self

    def patch(self, name: str) -> Patch:
        for p in self.patches:
            if p.name == name:
                return p
        raise KeyError(name)

    @property
    def volume(self) -> float:
        return self.size[0] * self.size[1] * self.size[2]

    def face_area(self, face: str) -> float:
        i = "xyz".index(face[0])
        a, b = [self.size[j] for j in range(3) if j != i]
        return a * b

    @property
    def is_2d(self) -> bool:
        return any(p.kind == "empty" for p in self.patches)


class Fluid(_Strict):
    """The carrier fluid (incompressible, Newtonian)."""

    name: Word = Field("air", description="phase name used in field names (U.air, alpha.air)")
    density: Positive = Field(description="density [kg/m3]")
    viscosity: Positive = Field(description="dynamic viscosity [Pa s]")
    velocity: Vec3 = Field((0.0, 0.0, 0.0), description="initial velocity [m/s]")
    gravity: Vec3 = Field((0.0, 0.0, -9.81), description="gravitational acceleration [m/s2]")
    turbulence: Literal["laminar", "kEpsilon", "kOmegaSST", "realizableKE"] = Field(
        "laminar", description="laminar, or the RAS model of the carrier"
    )
    turbulence_intensity: Annotated[float, Field(gt=0, le=0.5)] = Field(
        0.05, description="RAS only: inlet/initial turbulence intensity [-]"
    )
    mixing_length: Positive | None = Field(
        None,
        description="RAS only: turbulence length scale [m] (default 7 % of the smallest box edge)",
    )

    @field_validator("velocity", "gravity")
    @classmethod
    def _finite(cls, v: Vec3) -> Vec3:
        return _finite_vec(v)

    @property
    def kinematic_viscosity(self) -> float:
        return self.viscosity / self.density


class FixedSize(_Strict):
    type: Literal["fixedValue"] = "fixedValue"
    value: Positive = Field(description="diameter [m]")


class NormalSize(_Strict):
    type: Literal["normal"]
    mean: Positive = Field(description="mean diameter [m]")
    std: Positive = Field(description="standard deviation [m]")
    min: Positive = Field(description="smallest diameter [m]")
    max: Positive = Field(description="largest diameter [m]")


class UniformSize(_Strict):
    type: Literal["uniform"]
    min: Positive = Field(description="smallest diameter [m]")
    max: Positive = Field(description="largest diameter [m]")


class RosinRammlerSize(_Strict):
    type: Literal["RosinRammler", "massRosinRammler"]
    d: Positive = Field(description="characteristic diameter [m]")
    n: Positive = Field(description="spread parameter [-]")
    min: Positive = Field(description="smallest diameter [m]")
    max: Positive = Field(description="largest diameter [m]")


SizeDistribution = Annotated[
    FixedSize | NormalSize | UniformSize | RosinRammlerSize, Field(discriminator="type")
]


class Particles(_Strict):
    """The dispersed phase: solid spheres (or near-spheres) of one material."""

    density: Positive = Field(description="material density [kg/m3]")
    diameter: Positive | None = Field(None, description="diameter [m] (monodisperse)")
    size_distribution: SizeDistribution | None = Field(
        None, description="a size distribution table instead of `diameter`"
    )
    sphericity: Annotated[float, Field(gt=0, le=1)] = Field(1.0, description="[-], 1 = sphere")
    youngs_modulus: Positive = Field(1e8, description="Young's modulus [Pa] (collisions)")
    poissons_ratio: Annotated[float, Field(ge=0, lt=0.5)] = Field(0.35, description="[-]")
    restitution: Fraction01 = Field(0.9, description="particle-particle restitution [-]")
    friction: NonNegative = Field(0.1, description="particle-particle friction [-]")

    @model_validator(mode="after")
    def _one_size(self) -> Particles:
        if (self.diameter is None) == (self.size_distribution is None):
            raise ValueError("give exactly one of 'diameter' or [particles.size_distribution]")
        sd = self.size_distribution
        if sd is not None and hasattr(sd, "min") and sd.min >= sd.max:
            raise ValueError("size_distribution: 'min' must be below 'max'")
        return self

    @property
    def distribution(self) -> FixedSize | NormalSize | UniformSize | RosinRammlerSize:
        if self.size_distribution is not None:
            return self.size_distribution
        assert self.diameter is not None
        return FixedSize(value=self.diameter)

    @property
    def mean_diameter(self) -> float:
        """A representative (Sauter-like) diameter for dimensionless numbers [m]."""
        sd = self.distribution
        if isinstance(sd, FixedSize):
            return sd.value
        if isinstance(sd, NormalSize):
            return sd.mean
        if isinstance(sd, UniformSize):
            return 0.5 * (sd.min + sd.max)
        return min(max(sd.d, sd.min), sd.max)

    @property
    def min_diameter(self) -> float:
        sd = self.distribution
        return sd.value if isinstance(sd, FixedSize) else sd.min


class Box(_Strict):
    min: Vec3 = Field(description="minimum corner [m]")
    max: Vec3 = Field(description="maximum corner [m]")

    @model_validator(mode="after")
    def _ordered(self) -> Box:
        _finite_vec(self.min)
        _finite_vec(self.max)
        if not all(a < b for a, b in zip(self.min, self.max, strict=True)):
            raise ValueError("every 'min' component must be below 'max'")
        return self

    @property
    def volume(self) -> float:
        return math.prod(b - a for a, b in zip(self.min, self.max, strict=True))


class FillInjection(_Strict):
    """Parcels placed at t = 0 in a box region at a target particle volume fraction."""

    kind: Literal["fill"]
    region: Box = Field(description="box to fill, `{ min = [...], max = [...] }` [m]")
    volume_fraction: Annotated[float, Field(gt=0, le=0.64)] = Field(
        description="particle volume fraction in the region [-] (random close packing 0.64 max)"
    )
    arrangement: Literal["random", "lattice"] = Field(
        "random", description="uniform random positions, or a regular lattice"
    )
    seed: Annotated[int, Field(ge=0)] = Field(1, description="random seed (reproducible fills)")
    velocity: Vec3 = Field((0.0, 0.0, 0.0), description="initial parcel velocity [m/s]")


class PatchInjection(_Strict):
    """Parcels injected through a patch at a particle mass flow rate."""

    kind: Literal["patch"]
    patch: Word = Field(description="name of the patch to inject through")
    mass_flow_rate: Positive = Field(description="particle mass flow rate [kg/s]")
    velocity: Vec3 = Field(description="parcel injection velocity [m/s]")
    start: NonNegative = Field(0.0, description="start of injection [s]")
    duration: Positive | None = Field(None, description="[s] (default: until end_time)")


Injection = Annotated[FillInjection | PatchInjection, Field(discriminator="kind")]


class RunControl(_Strict):
    """Time controls and output."""

    end_time: Positive = Field(description="simulated end time [s]")
    write_interval: Positive | None = Field(None, description="[s] (default end_time/10)")
    time_step: Positive | Literal["auto"] = Field("auto", description="[s] or 'auto'")
    write_format: Literal["binary", "ascii"] = Field(
        "binary", description="OpenFOAM output format (binary reads 30-100x faster)"
    )
    parcel_budget: Annotated[int, Field(ge=10, le=10_000_000)] = Field(
        20_000, description="target number of parcels; sets particles per parcel"
    )
    timeout: Positive | None = Field(None, description="wall-clock limit of the solver [s]")

    @model_validator(mode="after")
    def _intervals(self) -> RunControl:
        if self.write_interval is not None and self.write_interval > self.end_time:
            raise ValueError("write_interval must not exceed end_time")
        if self.time_step != "auto" and self.time_step > self.end_time:
            raise ValueError("time_step must not exceed end_time")
        return self

    @property
    def write_every(self) -> float:
        return self.write_interval if self.write_interval is not None else self.end_time / 10


class ModelOverrides(_Strict):
    """Choices the user imposes; each wins over the advisor (which says if it disagrees)."""

    solver: Literal["MPPICFoam", "DPMFoam", "icoUncoupledKinematicParcelFoam"] | None = Field(
        None, description="OpenFOAM solver"
    )
    coupling: Literal["one-way", "two-way", "four-way"] | None = Field(
        None, description="coupling regime"
    )
    drag: (
        Literal["sphereDrag", "WenYuDrag", "ErgunWenYuDrag", "PlessisMasliyahDrag", "nonSphereDrag"]
        | None
    ) = Field(None, description="drag law (OpenFOAM v1912 names)")
    collisions: Literal["none", "pairCollision"] | None = Field(
        None, description="resolved soft-sphere collisions (DPMFoam)"
    )
    packing: Literal["none", "explicit", "implicit"] | None = Field(
        None, description="MPPIC packing model (MPPICFoam)"
    )
    dispersion: Literal["none", "stochasticDispersionRAS", "gradientDispersionRAS"] | None = Field(
        None, description="turbulent dispersion (needs a RAS carrier)"
    )
    particles_per_parcel: Positive | None = Field(None, description="particles in each parcel")
    integration: Literal["Euler", "analytical"] | None = Field(
        None, description="parcel velocity integration scheme"
    )
    alpha_packed: Annotated[float, Field(gt=0.3, lt=0.75)] | None = Field(
        None, description="packed-bed particle volume fraction [-]"
    )
    time_step: Positive | None = Field(None, description="solver time step [s]")


class Scene(_Strict):
    """A complete scene; see docs/scene-format.md for every key, its unit and default."""

    name: Annotated[str, Field(pattern=NAME_PATTERN, max_length=80)] = Field(
        description="scene name (letters, digits, '_', '.', '-')"
    )
    description: Annotated[str, Field(max_length=2000)] = Field(
        "", description="free text for the report (never written into a dictionary)"
    )
    domain: Domain = Field(description="see [domain]")
    fluid: Fluid = Field(description="see [fluid]")
    particles: Particles = Field(description="see [particles]")
    injection: list[Injection] = Field(min_length=1, description="see [[injection]]")
    run: RunControl = Field(description="see [run]")
    model: ModelOverrides = Field(ModelOverrides(), description="see [model]")

    @model_validator(mode="after")
    def _cross_checks(self) -> Scene:
        names = {p.name for p in self.domain.patches}
        for i, inj in enumerate(self.injection):
            if isinstance(inj, PatchInjection):
                if inj.patch not in names:
                    raise ValueError(
                        f"injection[{i}].patch: no patch named {inj.patch!r} "
                        f"(patches: {', '.join(sorted(names))})"
                    )
                if self.domain.patch(inj.patch).kind == "empty":
                    raise ValueError(f"injection[{i}].patch: cannot inject through empty patch")
            if isinstance(inj, FillInjection):
                lo = self.domain.origin
                hi = tuple(o + s for o, s in zip(lo, self.domain.size, strict=True))
                for k in range(3):
                    if inj.region.min[k] < lo[k] - 1e-12 or inj.region.max[k] > hi[k] + 1e-12:
                        raise ValueError(
                            f"injection[{i}].region must lie inside the domain "
                            f"[{lo}, {hi}] (axis {'xyz'[k]})"
                        )
        if self.fluid.turbulence == "laminar" and self.model.dispersion not in (None, "none"):
            raise ValueError(
                f"model.dispersion = {self.model.dispersion!r} with a laminar carrier: OpenFOAM "
                "accepts it silently and does nothing (no k, epsilon); set fluid.turbulence to a "
                f"RAS model ({', '.join(RAS_MODELS)}) or remove model.dispersion"
            )
        if (
            self.model.solver == "icoUncoupledKinematicParcelFoam"
            and self.fluid.turbulence != "laminar"
        ):
            raise ValueError("icoUncoupledKinematicParcelFoam carries a frozen laminar flow only")
        return self

    @property
    def gravity_magnitude(self) -> float:
        return math.sqrt(sum(c * c for c in self.fluid.gravity))


# --------------------------------------------------------------------------- loading & errors


def _unwrap(tp: Any) -> Any:
    """Strip Annotated/Optional layers from a type annotation."""
    while True:
        origin = typing.get_origin(tp)
        if origin is Annotated:
            tp = typing.get_args(tp)[0]
        elif origin in (Union, types.UnionType):
            args = [a for a in typing.get_args(tp) if a is not type(None)]
            if len(args) == 1:
                tp = args[0]
            else:
                return tp
        else:
            return tp


def _allowed_keys(loc: tuple[Any, ...]) -> list[str] | None:
    """Field names valid at the parent of ``loc`` (for did-you-mean), or None if unknown."""
    tp: Any = Scene
    for part in loc[:-1]:
        tp = _unwrap(tp)
        origin = typing.get_origin(tp)
        if isinstance(part, int) and origin is list:
            tp = typing.get_args(tp)[0]
            continue
        if origin in (Union, types.UnionType):
            members = [_unwrap(a) for a in typing.get_args(tp)]
            match = [
                m
                for m in members
                if isinstance(m, type)
                and issubclass(m, BaseModel)
                and any(part in typing.get_args(f.annotation) for f in m.model_fields.values())
            ]
            if not match:
                return None
            tp = match[0]
            continue
        if isinstance(tp, type) and issubclass(tp, BaseModel) and isinstance(part, str):
            if part not in tp.model_fields:
                return None
            tp = tp.model_fields[part].annotation
            continue
        return None
    tp = _unwrap(tp)
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return list(tp.model_fields)
    return None


def _loc_str(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in (
            "fill",
            "patch",
            "fixedValue",
            "normal",
            "uniform",
            "RosinRammler",
            "massRosinRammler",
            "function-after",
            "tagged-union",
        ):
            continue  # discriminator tags pydantic inserts into the location
        else:
            out += ("." if out else "") + str(part)
    return out or "(scene)"


def _problems(err: ValidationError) -> list[tuple[str, str]]:
    problems = []
    for e in err.errors(include_url=False):
        loc = tuple(e["loc"])
        msg = e["msg"]
        if e["type"] == "extra_forbidden":
            allowed = _allowed_keys(loc) or []
            close = difflib.get_close_matches(str(loc[-1]), allowed, n=1)
            msg = "unknown key"
            if close:
                msg += f"; did you mean {close[0]!r}?"
            if allowed:
                msg += f" (valid: {', '.join(allowed)})"
        elif e["type"] == "missing":
            msg = "required field is missing"
        elif e["type"] == "string_pattern_mismatch":
            msg = (
                f"must be a plain name: a letter, then letters, digits or '_' (got {e['input']!r})"
            )
        elif "input" in e and e["type"] not in ("model_type", "dict_type"):
            shown = repr(e["input"])
            if len(shown) > 60:
                shown = shown[:57] + "..."
            msg = f"{msg} (got {shown})"
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, ") :]
        problems.append((_loc_str(loc), msg))
    return problems


def parse_scene(data: dict[str, Any], source: str = "<scene>") -> Scene:
    """Validate a scene mapping; raises :class:`SceneError` listing every problem."""
    try:
        return Scene.model_validate(data)
    except ValidationError as err:
        raise SceneError(source, _problems(err)) from None


def load_scene(path: str | Path) -> Scene:
    """Read and validate a TOML scene file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise SceneError(str(path), [("(file)", f"cannot read: {exc.strerror}")]) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SceneError(str(path), [("(TOML)", str(exc))]) from None
    return parse_scene(data, str(path))
