"""The mesh: blockMeshDict blocks, vertices and patches of the box, or an imported mesh.

Cell zones of a box domain cut it into blocks at the cell faces nearest to each zone's box, so
that the cells are those of the single-block mesh and the blocks inside a zone carry its name.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from lptfoam.scene import Scene, SymmetricGrading

# blockMesh hex vertex numbering: 0..3 at zmin (x0y0, x1y0, x1y1, x0y1), 4..7 the same at zmax.
FACE_VERTICES = {
    "xmin": (0, 4, 7, 3),
    "xmax": (1, 2, 6, 5),
    "ymin": (0, 1, 5, 4),
    "ymax": (3, 7, 6, 2),
    "zmin": (0, 3, 2, 1),
    "zmax": (4, 5, 6, 7),
}
MESH_PATCH_TYPE = {
    "wall": "wall",
    "inlet": "patch",
    "outlet": "patch",
    "symmetry": "symmetry",
    "empty": "empty",
}


def _axis_parts(scene: Scene, axis: int) -> list[tuple[int, int, float]]:
    """Grading parts of an axis as (first cell, end cell, expansion last/first)."""
    assert scene.domain.cells is not None  # a box domain
    n, g = scene.domain.cells[axis], scene.domain.grading[axis]
    if isinstance(g, SymmetricGrading):
        h = max(1, round(n / 2))
        parts = [(0, h, g.symmetric)]
        if n > h:
            parts.append((h, n, 1.0 / g.symmetric))
        return parts
    return [(0, n, float(g))]


def _grading(scene: Scene, axis: int, i0: int, i1: int) -> Any:
    """blockMesh grading of cells [i0, i1) of ``axis``: a ratio or a multi-grading list."""
    sizes = scene.domain.cell_sizes(axis)
    total = sum(sizes[i0:i1])
    segs = []
    for a, b, ratio in _axis_parts(scene, axis):
        lo, hi = max(a, i0), min(b, i1)
        if hi <= lo:
            continue
        m = b - a
        q = ratio ** (1.0 / (m - 1)) if m > 1 else 1.0
        expansion = q ** (hi - lo - 1)
        segs.append((sum(sizes[lo:hi]) / total, (hi - lo) / (i1 - i0), expansion))
    if len(segs) == 1:
        return segs[0][2]
    return segs


def block_mesh(scene: Scene, zones: list[tuple[str, Any]]) -> dict[str, Any]:
    """Blocks, vertices and patches of the blockMeshDict.

    One block for the box; with cell zones the box is cut at the cell faces nearest to each
    zone's box (so the cells are exactly those of the single-block mesh) and the blocks inside
    a zone carry its name.
    """
    dom = scene.domain
    assert dom.cells is not None and dom.size is not None  # a box domain
    edges = []  # cell-face coordinates per axis
    for ax in range(3):
        sizes = dom.cell_sizes(ax)
        e = np.concatenate([[0.0], np.cumsum(sizes)]) * (dom.size[ax] / sum(sizes))
        e += dom.origin[ax]
        e[0], e[-1] = dom.origin[ax], dom.upper[ax]
        edges.append(e)
    cuts: list[list[int]] = [[0, dom.cells[ax]] for ax in range(3)]
    zone_ranges = []
    for name, region in zones:
        rng = []
        for ax in range(3):
            e = edges[ax]
            i0 = int(np.argmin(abs(e - region.min[ax])))
            i1 = int(np.argmin(abs(e - region.max[ax])))
            if i1 <= i0:
                i1 = min(i0 + 1, dom.cells[ax])
                i0 = i1 - 1
            cuts[ax] += [i0, i1]
            rng.append((i0, i1))
        zone_ranges.append((name, rng))
    cuts = [sorted(set(c)) for c in cuts]
    vid = {}
    vertices: list[tuple[float, float, float]] = []
    for k in cuts[2]:
        for j in cuts[1]:
            for i in cuts[0]:
                vid[(i, j, k)] = len(vertices)
                vertices.append((float(edges[0][i]), float(edges[1][j]), float(edges[2][k])))
    blocks = []
    faces: dict[str, list[tuple[int, int, int, int]]] = {f: [] for f in FACE_VERTICES}
    for a in range(len(cuts[0]) - 1):
        for b in range(len(cuts[1]) - 1):
            for c in range(len(cuts[2]) - 1):
                i0, i1 = cuts[0][a], cuts[0][a + 1]
                j0, j1 = cuts[1][b], cuts[1][b + 1]
                k0, k1 = cuts[2][c], cuts[2][c + 1]
                corners = (
                    (i0, j0, k0), (i1, j0, k0), (i1, j1, k0), (i0, j1, k0),
                    (i0, j0, k1), (i1, j0, k1), (i1, j1, k1), (i0, j1, k1),
                )  # fmt: skip
                hexv = tuple(vid[x] for x in corners)
                inside = [
                    n for n, r in zone_ranges
                    if r[0][0] <= i0 and i1 <= r[0][1] and r[1][0] <= j0 and j1 <= r[1][1]
                    and r[2][0] <= k0 and k1 <= r[2][1]
                ]  # fmt: skip
                if len(inside) > 1:
                    raise ValueError(f"cell zones {', '.join(inside)} overlap; zones must not")
                blocks.append({
                    "vertices": hexv, "zone": inside[0] if inside else None,
                    "cells": (i1 - i0, j1 - j0, k1 - k0),
                    "grading": (_grading(scene, 0, i0, i1), _grading(scene, 1, j0, j1),
                                _grading(scene, 2, k0, k1)),
                })  # fmt: skip
                n = dom.cells
                on = {"xmin": i0 == 0, "xmax": i1 == n[0], "ymin": j0 == 0, "ymax": j1 == n[1],
                      "zmin": k0 == 0, "zmax": k1 == n[2]}  # fmt: skip
                for f, yes in on.items():
                    if yes:
                        faces[f].append(tuple(hexv[v] for v in FACE_VERTICES[f]))  # type: ignore[arg-type]
    return {
        "imported": None,
        "vertices": vertices,
        "blocks": blocks,
        "cells": dom.cells,
        "n_cells": dom.cells[0] * dom.cells[1] * dom.cells[2],
        "patches": [
            {"name": p.name, "type": MESH_PATCH_TYPE[p.kind],
             "faces": [fv for f in p.faces or () for fv in faces[f]]}
            for p in scene.domain.patches
        ],
    }  # fmt: skip


def imported_mesh(scene: Scene) -> dict[str, Any]:
    """An imported mesh: how it reaches constant/polyMesh and the type of each patch."""
    info = scene.domain.mesh_info
    return {
        "imported": {"format": info.format, "file": "mesh.msh", "source": str(info.source)},
        "n_cells": info.n_cells,
        "patches": [{"name": p.name, "type": MESH_PATCH_TYPE[p.kind]}
                    for p in scene.domain.patches],
    }  # fmt: skip
