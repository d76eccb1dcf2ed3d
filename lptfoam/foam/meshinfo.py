"""Imported meshes measured: what the advisor, the scene checks and the case writer need.

A scene's ``domain.mesh`` names a gmsh ``.msh`` (2.2 ASCII, or any file meshio reads) or a
folder holding a ``polyMesh``; :func:`load_mesh` reads it once, at validation, and measures
without OpenFOAM: the bounding box, the volume, the smallest cell edge, the patches (their names
from gmsh physical surface groups or the ``boundary`` file, with their outward face area
vectors), the cell zones and a tetrahedral decomposition that tells whether a point lies inside
the mesh (fill injections place parcels only there).

Into the case (:func:`copy_mesh`) the mesh goes as ``mesh.msh`` (gmsh 2.2 ASCII, what
``gmshToFoam`` reads; files in other formats are converted through meshio) that ``Allpre``
turns into ``constant/polyMesh`` with ``gmshToFoam`` and ``changeDictionary`` (the patch
types), or as a ``constant/polyMesh`` written afresh from the checked files
(:mod:`lptfoam.foam.meshcopy`) with the scene's patch types. Every file is treated as hostile:
directives, expansions, links and special files are refused (:mod:`lptfoam.foam.untrusted`).
"""

from __future__ import annotations

import math
import os
import stat
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from .gmsh import ELEMENTS, GmshMesh, is_msh22, parse_msh22, read_meshio, read_msh22, write_msh22
from .meshcopy import CheckedPolyMesh, find_polymesh, read_polymesh, write_polymesh
from .tetlocate import TetLocator, tet_volumes
from .untrusted import MeshImportError, UnsafeFile, kind_of, open_regular

__all__ = ["MeshImportError", "MeshInfo", "copy_mesh", "load_mesh"]

#: tetrahedra of each volume element (gmsh node order)
TETS = {
    4: [(0, 1, 2, 3)],
    5: [(0, 1, 2, 6), (0, 2, 3, 6), (0, 3, 7, 6), (0, 7, 4, 6), (0, 4, 5, 6), (0, 5, 1, 6)],
    6: [(0, 1, 2, 3), (1, 2, 3, 4), (2, 3, 4, 5)],
    7: [(0, 1, 2, 4), (0, 2, 3, 4)],
}
#: faces of each volume element (gmsh node order), to find the boundary
FACES: dict[int, list[tuple[int, ...]]] = {
    4: [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)],
    5: [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)],
    6: [(0, 2, 1), (3, 4, 5), (0, 1, 4, 3), (1, 2, 5, 4), (2, 0, 3, 5)],
    7: [(0, 3, 2, 1), (0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)],
}
#: edges of each volume element
EDGES = {
    4: [(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)],
    5: [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
        (0, 4), (1, 5), (2, 6), (3, 7)],
    6: [(0, 1), (1, 2), (2, 0), (3, 4), (4, 5), (5, 3), (0, 3), (1, 4), (2, 5)],
    7: [(0, 1), (1, 2), (2, 3), (3, 0), (0, 4), (1, 4), (2, 4), (3, 4)],
}  # fmt: skip


@dataclass
class MeshInfo:
    """What lptfoam needs to know of an imported mesh."""

    format: str  #: "gmsh" (goes through gmshToFoam) or "polyMesh" (written afresh)
    source: Path  #: the .msh file or the polyMesh directory
    n_cells: int
    volume: float
    min_edge: float
    lower: np.ndarray
    upper: np.ndarray
    #: patch name -> outward face area vectors (F, 3)
    patch_areas: dict[str, np.ndarray]
    tets: np.ndarray  #: (T, 4, 3) tetrahedra covering the mesh (inside test)
    gmsh: GmshMesh | None = None  #: the mesh to write as mesh.msh (gmsh format only)
    #: cell zone name -> volume [m3] (gmsh physical volumes, which gmshToFoam makes cellZones;
    #: a polyMesh's cellZones file)
    zones: dict[str, float] = field(default_factory=dict)
    zones_problem: str = ""  #: why the polyMesh's cellZones could not be read ("" if read)
    folder: Path | None = None  #: the folder the user named, holding the polyMesh
    _fractions: dict[str, float] = field(default_factory=dict, repr=False)

    @property
    def patch_names(self) -> list[str]:
        return list(self.patch_areas)

    def inside_fraction(self, region: object, samples: int = 20_000, seed: int = 12345) -> float:
        """Fraction of a fill region (Box, Cylinder) inside the cells: seeded Monte Carlo."""
        key = f"{region!r}/{samples}/{seed}"
        if key not in self._fractions:
            pts = _region_points(region, samples, seed)
            self._fractions[key] = float(self.inside(pts).mean())
        return self._fractions[key]

    def inside(self, points: np.ndarray) -> np.ndarray:
        """True for each point inside some tetrahedron of the mesh."""
        return self._locator.inside(np.asarray(points, float).reshape(-1, 3))

    @cached_property
    def _locator(self) -> TetLocator:
        return TetLocator(self.tets)


def _face_vectors(pts: np.ndarray) -> np.ndarray:
    """Area vectors (F, 3) of faces given as (F, k, 3) point arrays (fan from the centre)."""
    c = pts.mean(axis=1, keepdims=True)
    nxt = np.roll(pts, -1, axis=1)
    return 0.5 * np.cross(pts - c, nxt - c).sum(axis=1)


def _measure_gmsh(g: GmshMesh, source: Path) -> MeshInfo:
    vols = {t: v for t, v in g.elements.items() if ELEMENTS[t][1] == 3}
    if not vols:
        raise MeshImportError(f"{source}: no volume elements (tetrahedra, hexahedra, ...)")
    tets, edges, n_cells = [], [], 0
    face_count: dict[tuple[int, ...], int] = {}
    face_out: dict[tuple[int, ...], tuple[int, ...]] = {}
    for etype, (conn, _) in vols.items():
        n_cells += len(conn)
        for tet in TETS[etype]:
            tets.append(g.nodes[conn[:, tet]])
        for e in EDGES[etype]:
            edges.append(np.linalg.norm(g.nodes[conn[:, e[0]]] - g.nodes[conn[:, e[1]]], axis=1))
        for f in FACES[etype]:
            for row in conn[:, f]:
                key = tuple(sorted(row.tolist()))
                face_count[key] = face_count.get(key, 0) + 1
                face_out[key] = tuple(row.tolist())
    all_tets = np.concatenate(tets)
    zones: dict[str, float] = {}
    for etype, (conn, phys) in vols.items():
        for tag in np.unique(phys):
            if int(tag) == 0:
                continue
            sel = conn[phys == tag]
            v = sum(tet_volumes(g.nodes[sel[:, t]]).sum() for t in TETS[etype])
            name = g.group_name(3, int(tag))
            zones[name] = zones.get(name, 0.0) + float(v)
    boundary = {k for k, n in face_count.items() if n == 1}
    # centre of the cells beside each boundary face, to orient area vectors outwards
    centre = {}
    for etype, (conn, _) in vols.items():
        cc = g.nodes[conn].mean(axis=1)
        for f in FACES[etype]:
            for row, c in zip(conn[:, f], cc, strict=True):
                key = tuple(sorted(row.tolist()))
                if key in boundary:
                    centre[key] = c
    patch_areas: dict[str, list[np.ndarray]] = {}
    covered: set[tuple[int, ...]] = set()
    for etype, (conn, phys) in g.elements.items():
        if ELEMENTS[etype][1] != 2:
            continue
        for tag in np.unique(phys):
            rows = conn[phys == tag]
            name = g.group_name(2, int(tag))
            keys = [tuple(sorted(r.tolist())) for r in rows]
            inner = [k for k in keys if k not in boundary]
            if inner:
                raise MeshImportError(
                    f"{source}: surface group {name!r} holds {len(inner)} faces that are not "
                    "on the boundary (internal baffles are not supported)"
                )
            if int(tag) == 0:
                raise MeshImportError(
                    f"{source}: {len(rows)} boundary faces have no physical group; "
                    "gmshToFoam needs every boundary face in a named physical surface"
                )
            covered.update(keys)
            s = _face_vectors(g.nodes[rows])
            cc = np.array([centre[k] for k in keys])
            flip = np.einsum("ij,ij->i", s, g.nodes[rows].mean(axis=1) - cc) < 0
            s[flip] *= -1
            patch_areas.setdefault(name, []).append(s)
    missing = boundary - covered
    if missing:
        raise MeshImportError(
            f"{source}: {len(missing)} boundary faces belong to no physical surface group; "
            "gmshToFoam would put them in a patch 'defaultFaces'; give every boundary face a "
            "named physical surface"
        )
    return MeshInfo(
        "gmsh", source, n_cells, float(tet_volumes(all_tets).sum()),
        float(np.concatenate(edges).min()), g.nodes.min(axis=0), g.nodes.max(axis=0),
        {k: np.concatenate(v) for k, v in patch_areas.items()}, all_tets, g, zones,
    )  # fmt: skip


def _measure_polymesh(checked: CheckedPolyMesh, folder: Path) -> MeshInfo:
    mesh, pm = checked.mesh, checked.path
    fc, fa = mesh.face_centres, mesh.face_areas
    patch_areas = {p.name: fa[p.start_face : p.start_face + p.n_faces] for p in checked.patches}
    cc = mesh.cell_centres
    offs, labels, pts = mesh.face_offsets, mesh.face_points, mesh.points
    sizes = np.diff(offs)
    face_of = np.repeat(np.arange(mesh.n_faces), sizes)
    nxt = labels.copy()
    nxt[:-1] = labels[1:]
    nxt[offs[1:] - 1] = labels[offs[:-1]]  # close each face
    edge_len = np.linalg.norm(pts[labels] - pts[nxt], axis=1)
    tets = []
    cells_of = [(mesh.owner, np.arange(mesh.n_faces))]
    if mesh.n_internal_faces:
        cells_of.append((mesh.neighbour, np.arange(mesh.n_internal_faces)))
    for cells, faces in cells_of:
        sel = np.isin(face_of, faces)
        f = face_of[sel]
        c = cells[f]
        tets.append(np.stack([cc[c], fc[f], pts[labels[sel]], pts[nxt[sel]]], axis=1))
    zones = {name: float(mesh.cell_volumes[np.unique(cells)].sum())
             for name, cells in checked.zones.items()}  # fmt: skip
    return MeshInfo(
        "polyMesh", pm, mesh.n_cells, float(mesh.cell_volumes.sum()), float(edge_len.min()),
        pts.min(axis=0), pts.max(axis=0), patch_areas, np.concatenate(tets), zones=zones,
        zones_problem=checked.zones_problem, folder=folder,
    )  # fmt: skip


def _region_points(region: Any, n: int, seed: int) -> np.ndarray:
    """``n`` seeded uniform points in a fill region (Box ``min``/``max``, Cylinder ``base``/
    ``tip``/``radius``): the draws of ``lptfoam.case.positions.fill_shape(region, n, "random",
    seed=seed)``, so that the covered volume is the one the fill uses."""
    rng = np.random.default_rng(seed)
    if hasattr(region, "radius"):
        base, tip = np.asarray(region.base, np.float64), np.asarray(region.tip, np.float64)
        d = tip - base
        length = float(np.linalg.norm(d))
        axis = d / length
        t = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        e1 = np.cross(axis, t)
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(axis, e1)
        r = float(region.radius) * np.sqrt(rng.random(n))
        phi = 2 * math.pi * rng.random(n)
        h = length * rng.random(n)
        return (base + h[:, None] * axis + (r * np.cos(phi))[:, None] * e1
                + (r * np.sin(phi))[:, None] * e2)  # fmt: skip
    lo, hi = np.asarray(region.min, np.float64), np.asarray(region.max, np.float64)
    return lo + rng.random((n, 3)) * (hi - lo)


# ------------------------------------------------------------------------------ entry points


def load_mesh(path: str | Path) -> MeshInfo:
    """Read and measure an imported mesh (a polyMesh directory or a mesh file)."""
    path = Path(path)
    if path.is_dir():
        pm = find_polymesh(path)
        if pm is None:
            raise MeshImportError(
                f"{path}: a directory, but no polyMesh in it (looked for owner in "
                f"{path}, {path}/polyMesh, {path}/constant/polyMesh)"
            )
        return _measure_polymesh(read_polymesh(path, pm), path)
    real = _mesh_file(path)
    g = read_msh22(real) if is_msh22(real) else read_meshio(real)
    return _measure_gmsh(g, path)


def _mesh_file(path: Path) -> Path:
    """The file a mesh path names (a link the user gave is followed); never a special file."""
    real = path.resolve()
    try:
        mode = os.stat(real).st_mode
    except OSError:
        raise MeshImportError(f"no such file or directory: {path}") from None
    if not stat.S_ISREG(mode):
        raise UnsafeFile(path, f"{kind_of(mode)}: refused as a mesh file")
    return real


def copy_mesh(info: MeshInfo, case: Path, types: dict[str, str]) -> list[str]:
    """Put the mesh into ``case``; returns the files written (relative to ``case``).

    The source is read and checked again (it may have changed since it was measured).
    """
    if info.format == "gmsh":
        assert info.gmsh is not None
        real = _mesh_file(info.source)
        if is_msh22(real):
            with open_regular(real) as f:
                data = f.read()
            parse_msh22(data, info.source)  # the bytes written are the bytes checked
            (case / "mesh.msh").write_bytes(data)
        else:
            write_msh22(info.gmsh, case / "mesh.msh")
        return ["mesh.msh"]
    folder = info.folder if info.folder is not None else info.source
    write_polymesh(folder, info.source, case / "constant" / "polyMesh", types)
    return ["constant/polyMesh"]
