"""The ``[domain]`` table: a blockMesh box or an imported mesh, and its boundary patches."""

from __future__ import annotations

import functools
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import Field, PrivateAttr, ValidationInfo, field_validator, model_validator

from lptfoam.models.base import (
    Fraction01,
    NonNegative,
    Parameters,
    Positive,
    Word,
    finite_vec,
)
from lptfoam.scene.base import FACES, Face, Vec3, one_of
from lptfoam.scene.limits import DOMAIN_EDGE, YOUNGS_MODULUS, unreserved_patch_name

if TYPE_CHECKING:
    from lptfoam.scene.schema import Scene

    Outcome = str
else:
    Outcome = one_of("interactionResult")


class Patch(Parameters):
    """A named boundary patch made of one or more faces of the box."""

    name: Word = Field(
        description="patch name (an OpenFOAM word); on an imported mesh, the name of a mesh "
        "patch (gmsh physical surface group)"
    )
    faces: Annotated[list[Face], Field(min_length=1)] | None = Field(
        None, description="box faces forming this patch (box domains only; required there)"
    )
    kind: Literal["wall", "inlet", "outlet", "symmetry", "empty"] = Field(
        description="boundary kind"
    )
    velocity: Vec3 | None = Field(
        None,
        description="inlet superficial fluid velocity [m/s] (inlets only; DPMFoam/MPPICFoam "
        "carriers enter at velocity / alpha_c)",
    )
    particles: Outcome | None = Field(
        None, description="what a parcel does on hitting the patch (default by kind)"
    )
    e: Fraction01 = Field(1.0, description="normal restitution coefficient for rebound [-]")
    mu: NonNegative = Field(0.0, description="tangential friction coefficient for rebound [-]")
    youngs_modulus: Annotated[Positive, YOUNGS_MODULUS] | None = Field(
        None, description="walls: Young's modulus for wall collisions [Pa] (default: particles')"
    )
    poissons_ratio: Annotated[float, Field(ge=0, lt=0.5)] | None = Field(
        None, description="walls: Poisson's ratio for wall collisions [-] (default: particles')"
    )

    @field_validator("name")
    @classmethod
    def _unreserved(cls, v: str) -> str:
        return unreserved_patch_name(v)

    @model_validator(mode="after")
    def _check_kind(self) -> Patch:
        if self.kind == "inlet" and self.velocity is None:
            raise ValueError("an inlet needs 'velocity' (m/s vector)")
        if self.kind != "inlet" and self.velocity is not None:
            raise ValueError("'velocity' is only allowed on inlets")
        if self.velocity is not None:
            finite_vec(self.velocity)
        if self.kind == "empty" and self.particles is not None:
            raise ValueError("'particles' is meaningless on an empty (2-D) patch")
        return self

    @property
    def particle_interaction(self) -> str:
        if self.particles is not None:
            return self.particles
        return "escape" if self.kind in ("inlet", "outlet") else "rebound"


class SymmetricGrading(Parameters):
    """Cells refined towards both ends of an axis (a channel's two walls)."""

    symmetric: Annotated[float, Field(gt=0, le=1000)] = Field(
        description="size of the centre cell / size of the end cells [-]"
    )


Grading = Annotated[float, Field(gt=0, le=1000)] | SymmetricGrading


def _axis_cell_sizes(length: float, n: int, g: float | SymmetricGrading) -> list[float]:
    """Cell sizes along one axis as blockMesh makes them (simpleGrading / two-part grading)."""

    def geometric(L: float, m: int, ratio: float) -> list[float]:
        if m <= 1:
            return [L] * max(m, 1)
        q = ratio ** (1.0 / (m - 1))
        w = [q**i for i in range(m)]
        return [L * x / sum(w) for x in w]

    if isinstance(g, SymmetricGrading):
        first = max(1, round(n / 2))
        return geometric(length / 2, first, g.symmetric) + geometric(
            length / 2, n - first, 1.0 / g.symmetric
        )
    return geometric(length, n, g)


Edge = Annotated[Positive, DOMAIN_EDGE]


class Domain(Parameters):
    """An axis-aligned box meshed by blockMesh, or an imported mesh (``mesh``)."""

    size: tuple[Edge, Edge, Edge] | None = Field(
        None, description="box edge lengths [m] (required for a box)"
    )
    origin: Vec3 = Field((0.0, 0.0, 0.0), description="minimum corner [m]")
    cells: (
        tuple[
            Annotated[int, Field(ge=1, le=2000)],
            Annotated[int, Field(ge=1, le=2000)],
            Annotated[int, Field(ge=1, le=2000)],
        ]
        | None
    ) = Field(None, description="cells along x, y, z (required for a box)")
    patches: list[Patch] = Field(min_length=1, description="see [[domain.patches]]")
    grading: tuple[Grading, Grading, Grading] = Field(
        (1.0, 1.0, 1.0),
        description="per axis: last/first cell size (blockMesh simpleGrading), or "
        "`{ symmetric = r }` for cells refined towards both ends (centre/end size r)",
    )
    mesh: Annotated[str, Field(min_length=1, max_length=1000)] | None = Field(
        None,
        description="an imported mesh instead of the box, relative to the scene file: a gmsh "
        "`.msh` (patches from physical surface groups; other formats meshio reads are "
        "converted), or an OpenFOAM case or `polyMesh` directory; replaces size, origin, "
        "cells and grading",
    )

    _mesh: Any = PrivateAttr(None)

    @field_validator("origin")
    @classmethod
    def _finite_origin(cls, v: Vec3) -> Vec3:
        return finite_vec(v)

    @field_validator("mesh")
    @classmethod
    def _resolve_mesh(cls, v: str | None, info: ValidationInfo) -> str | None:
        if v is None:
            return v
        path = Path(v).expanduser()
        if not path.is_absolute():
            base = (info.context or {}).get("base_dir")
            path = Path(base if base is not None else Path.cwd()) / path
        return str(path.resolve())

    @model_validator(mode="after")
    def _check_patches(self) -> Domain:
        names: set[str] = set()
        for p in self.patches:
            if p.name in names:
                raise ValueError(f"patch name {p.name!r} used twice")
            names.add(p.name)
        if self.mesh is not None:
            return self._check_imported()
        for key in ("size", "cells"):
            if getattr(self, key) is None:
                raise ValueError(f"{key}: required field is missing (or give 'mesh')")
        seen: dict[str, str] = {}
        for i, p in enumerate(self.patches):
            if p.faces is None:
                raise ValueError(f"patches[{i}].faces: required field is missing (a box domain)")
            for f in p.faces:
                if f in seen:
                    raise ValueError(f"face {f} is in both patch {seen[f]!r} and {p.name!r}")
                seen[f] = p.name
        missing = [f for f in FACES if f not in seen]
        if missing:
            raise ValueError(f"faces {', '.join(missing)} belong to no patch; every face needs one")
        assert self.cells is not None
        n_cells = self.cells[0] * self.cells[1] * self.cells[2]
        if n_cells > 2_000_000:
            raise ValueError(f"{n_cells} cells: at most 2,000,000 allowed")
        for p in self.patches:
            if p.kind == "empty":
                assert p.faces is not None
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

    def _check_imported(self) -> Domain:
        from lptfoam.foam.meshinfo import MeshImportError

        for key in ("size", "origin", "cells", "grading"):
            if key in self.model_fields_set:
                raise ValueError(
                    f"{key}: a setting of the box; an imported mesh (domain.mesh) brings its own "
                    "cells (remove it)"
                )
        for i, p in enumerate(self.patches):
            if p.faces is not None:
                raise ValueError(
                    f"patches[{i}].faces: box faces mean nothing on an imported mesh; the patch "
                    "is the mesh patch of the same name"
                )
        assert self.mesh is not None
        path = Path(self.mesh)
        try:
            stat = path.stat()
            info = _load_mesh(str(path), stat.st_mtime_ns, stat.st_size)
        except FileNotFoundError:
            raise ValueError(
                f"mesh: no such file or directory: {path} (a relative path is taken relative "
                "to the scene file)"
            ) from None
        except MeshImportError as err:
            raise ValueError(f"mesh: {err}") from None
        mesh_names = info.patch_names
        listed = ", ".join(mesh_names)
        for i, p in enumerate(self.patches):
            if p.name not in info.patch_areas:
                raise ValueError(
                    f"patches[{i}].name: the mesh has no patch {p.name!r} (its patches: {listed})"
                )
        unassigned = [n for n in mesh_names if n not in {p.name for p in self.patches}]
        if unassigned:
            raise ValueError(
                f"patches: mesh patch(es) {', '.join(unassigned)} have no kind; give each a "
                f"[[domain.patches]] table with name and kind (the mesh's patches: {listed})"
            )
        if info.n_cells > 2_000_000:
            raise ValueError(f"mesh: {info.n_cells} cells: at most 2,000,000 allowed")
        self._mesh = info
        return self

    @property
    def imported(self) -> bool:
        """True for an imported mesh (``domain.mesh``), False for the blockMesh box."""
        return self.mesh is not None

    @property
    def mesh_info(self) -> Any:
        """The measured imported mesh (:class:`lptfoam.foam.meshinfo.MeshInfo`) or None."""
        return self._mesh

    def patch(self, name: str) -> Patch:
        for p in self.patches:
            if p.name == name:
                return p
        raise KeyError(name)

    @property
    def extent(self) -> Vec3:
        """Edge lengths of the bounding box [m] (the box's size)."""
        if self._mesh is not None:
            e = self._mesh.upper - self._mesh.lower
            return (float(e[0]), float(e[1]), float(e[2]))
        assert self.size is not None
        return self.size

    @property
    def lower(self) -> Vec3:
        """Minimum corner of the bounding box [m]."""
        if self._mesh is not None:
            lo = self._mesh.lower
            return (float(lo[0]), float(lo[1]), float(lo[2]))
        return self.origin

    @property
    def volume(self) -> float:
        """Volume of the domain [m3] (of the cells, for an imported mesh)."""
        if self._mesh is not None:
            return float(self._mesh.volume)
        assert self.size is not None
        return self.size[0] * self.size[1] * self.size[2]

    @property
    def n_cells(self) -> int:
        if self._mesh is not None:
            return int(self._mesh.n_cells)
        assert self.cells is not None
        return self.cells[0] * self.cells[1] * self.cells[2]

    def face_area(self, face: str) -> float:
        """Area of one face of the box [m2]."""
        i = "xyz".index(face[0])
        a, b = [self.extent[j] for j in range(3) if j != i]
        return a * b

    def patch_area(self, name: str) -> float:
        """Area of a patch [m2]."""
        if self._mesh is not None:
            return float(np.linalg.norm(self._mesh.patch_areas[name], axis=1).sum())
        faces = self.patch(name).faces or []
        return sum(self.face_area(f) for f in faces)

    def inflow(self, name: str, velocity: Vec3) -> float:
        """Volume flow [m3/s] into the domain through patch ``name`` at ``velocity``."""
        if self._mesh is not None:
            flux = self._mesh.patch_areas[name] @ np.asarray(velocity, float)
            return float(np.maximum(0.0, -flux).sum())
        total = 0.0
        for f in self.patch(name).faces or []:
            i = "xyz".index(f[0])
            inward = 1.0 if f.endswith("min") else -1.0
            total += max(0.0, inward * velocity[i]) * self.face_area(f)
        return total

    def inlet_flow(self, name: str) -> float:
        """Carrier volume flow into the domain through patch ``name`` at its own velocity
        [m3/s] (0 for a patch without one)."""
        p = self.patch(name)
        if p.velocity is None:
            return 0.0
        return self.inflow(name, p.velocity)

    @property
    def upper(self) -> Vec3:
        """Maximum corner of the bounding box [m]."""
        o, sz = self.lower, self.extent
        return (o[0] + sz[0], o[1] + sz[1], o[2] + sz[2])

    def cell_sizes(self, axis: int) -> list[float]:
        """Cell sizes along ``axis`` (0, 1, 2) of the box [m]."""
        assert self.size is not None and self.cells is not None, "a box domain only"
        return _axis_cell_sizes(self.size[axis], self.cells[axis], self.grading[axis])

    @property
    def min_cell_size(self) -> float:
        """The smallest cell edge, grading included [m]."""
        if self._mesh is not None:
            return float(self._mesh.min_edge)
        return min(min(self.cell_sizes(i)) for i in range(3))

    def contains(self, lo: Vec3, hi: Vec3, tol: float = 1e-12) -> int | None:
        """None if the box [lo, hi] lies inside the bounding box, else the first offending axis."""
        bottom, top = self.lower, self.upper
        for k in range(3):
            if lo[k] < bottom[k] - tol or hi[k] > top[k] + tol:
                return k
        return None

    def inside(self, points: Any) -> np.ndarray:
        """For each point (N, 3): does it lie in the domain (in a cell of an imported mesh)?"""
        p = np.asarray(points, float).reshape(-1, 3)
        if self._mesh is not None:
            return self._mesh.inside(p)
        return np.all((p >= np.asarray(self.lower)) & (p <= np.asarray(self.upper)), axis=1)

    def region_volume(self, region: Any) -> float:
        """Volume of the part of a fill region (Box, Cylinder) inside the domain [m3].

        The region itself on a box (it must lie inside); on an imported mesh the region's
        volume times the fraction of 20,000 seeded random points of it that lie in a cell.
        """
        if self._mesh is None:
            return float(region.volume)
        return float(region.volume) * self._mesh.inside_fraction(region)

    def zone_volume(self, zone: str) -> float | None:
        """Volume of a cell zone of an imported mesh [m3] (None if the mesh has none such)."""
        if self._mesh is None:
            return None
        return self._mesh.zones.get(zone)


def inflow_rate(scene: Scene, patch: str) -> float:
    """Carrier volume flow into the domain through an inlet patch [m3/s]."""
    return scene.domain.inlet_flow(patch)


@functools.lru_cache(maxsize=16)
def _load_mesh(path: str, mtime_ns: int, size: int) -> Any:
    from lptfoam.foam.meshinfo import load_mesh

    return load_mesh(path)
