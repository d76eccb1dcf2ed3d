"""Parcel positions from barycentric coordinates, checked against the positions v1912 writes.

ESI v1912 writes each cloud's places twice, as barycentric ``coordinates`` and as Cartesian
``positions``; Foundation writes only the first. The real runs here (MPPICFoam's column
tutorial, on a mesh skewed so its side faces are warped, serial and decomposed in two) give
both, and the positions computed from the coordinates must be the ones OpenFOAM wrote. The
small hand-made meshes check what a blockMesh box never needs: a face whose first point gives a
degenerate tet, and the base point of a coupled face seen from its two sides.
"""

from __future__ import annotations

import gzip
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamFile

from lptfoam.foam.barycentric import BarycentricError, Coupling, TetDecomposition
from lptfoam.foam.polymesh import read_mesh
from lptfoam.results.cloudfiles import read_barycentric, read_positions

TIMES = ("0.002", "0.004")
CLOUD = Path("lagrangian/kinematicCloud")


def _sh(cmd: list[str], case: Path, env: dict) -> None:
    p = subprocess.run(cmd, cwd=case, env=env | {"PWD": str(case)}, capture_output=True,
                       text=True, timeout=240)  # fmt: skip
    assert p.returncode == 0, f"{cmd} failed in {case}:\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}"


@pytest.fixture(scope="module")
def column(of_env, tutorials, tmp_path_factory) -> dict[str, Path]:
    """MPPICFoam/column for 20 steps, ASCII at 16 digits, top corner pulled out (warped sides);
    once serial, once decomposed in two along the column (processor directories kept)."""
    root = tmp_path_factory.mktemp("barycentric")
    runs = {}
    for name in ("serial", "parallel"):
        case = root / name
        shutil.copytree(tutorials / "MPPICFoam" / "column", case)
        positions = case / "constant" / "kinematicCloudPositions.gz"
        if positions.exists():
            (case / "constant" / "kinematicCloudPositions").write_bytes(
                gzip.decompress(positions.read_bytes())
            )
            positions.unlink()
        cd = case / "system" / "controlDict"
        text = cd.read_text()
        for key, value in (("endTime", "0.004"), ("writeInterval", "0.002"),
                           ("writeFormat", "ascii"), ("writePrecision", "16")):  # fmt: skip
            text = re.sub(rf"(?m)^{key}\s+[^;]*;", f"{key} {value};", text)
        cd.write_text(text)
        bm = case / "system" / "blockMeshDict"
        bm.write_text(bm.read_text().replace("( 9.2  9.2 300)", "( 11.0 10.5 300)"))
        _sh(["blockMesh"], case, of_env)
        if name == "serial":
            _sh(["MPPICFoam"], case, of_env)
        else:
            (case / "system" / "decomposeParDict").write_text(
                "FoamFile { version 2.0; format ascii; class dictionary; "
                "object decomposeParDict; }\nnumberOfSubdomains 2;\nmethod simple;\n"
                "coeffs { n (1 1 2); }\n"
            )
            _sh(["decomposePar"], case, of_env)
            _sh(["mpirun", "--allow-run-as-root", "-np", "2", "MPPICFoam", "-parallel"],
                case, of_env)  # fmt: skip
        runs[name] = case
    return runs


def _decomposition(case: Path, coupling: Coupling | None = None) -> TetDecomposition:
    m = read_mesh(case)
    return TetDecomposition(m.points, m.face_offsets, m.face_points, m.owner, m.neighbour,
                            m.cell_centres, coupling)  # fmt: skip


def _compare(tets: TetDecomposition, cloud: Path) -> int:
    coords, cell, tet_face, tet_pt = read_barycentric(cloud / "coordinates")
    written, written_cell = read_positions(cloud / "positions")
    assert np.array_equal(cell, written_cell)
    got = tets.positions(coords, cell, tet_face, tet_pt)
    # 16 written digits on a 0.3 m column: agreement to far below a micrometre
    np.testing.assert_allclose(got, written, rtol=0, atol=1e-13)
    return len(got)


@pytest.mark.openfoam
def test_positions_from_coordinates_are_the_written_positions(column):
    tets = _decomposition(column["serial"])
    assert (tets.base_points == 0).all()  # a hex mesh: every face's first point will do
    counts = [_compare(tets, column["serial"] / t / CLOUD) for t in TIMES]
    assert min(counts) > 1000


def _processor_coupling(case: Path, proc: int) -> Coupling:
    """The processor faces of processor ``proc``, with the cell centres across them."""
    faces, centres, owner = [], [], []
    for name, patch in FoamFile(case / f"processor{proc}/constant/polyMesh/boundary")[None]:
        if patch["type"] != "processor":
            continue
        other = patch["neighbProcNo"]
        them = read_mesh(case / f"processor{other}")
        mirror = dict(FoamFile(case / f"processor{other}/constant/polyMesh/boundary")[None])[
            f"procBoundary{other}to{proc}"
        ]
        mine = np.arange(patch["startFace"], patch["startFace"] + patch["nFaces"])
        theirs = np.arange(mirror["startFace"], mirror["startFace"] + mirror["nFaces"])
        assert len(mine) == len(theirs), name
        faces.append(mine)
        centres.append(them.cell_centres[them.owner[theirs]])
        owner.append(np.full(len(mine), proc < other))
    return Coupling(np.concatenate(faces), np.concatenate(centres), np.concatenate(owner))


@pytest.mark.openfoam
def test_decomposed_positions_from_coordinates_are_the_written_positions(column):
    case = column["parallel"]
    total = 0
    for proc in (0, 1):
        tets = _decomposition(case / f"processor{proc}", _processor_coupling(case, proc))
        for t in TIMES:
            total += _compare(tets, case / f"processor{proc}" / t / CLOUD)
    assert total > 2000


# ------------------------------------------------------------------ hand-made meshes

#: a unit cube whose bottom face (z = 0) has an extra point (0.5, 0, 0) on its first edge, so
#: the fan from the face's first point starts with a flat tet (points 0, 8, 1 on one line)
CUBE_POINTS = np.array([
    (0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
    (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1),
    (0.5, 0, 0),
], float)  # fmt: skip
CUBE_FACES = [
    [0, 3, 2, 1, 8],  # z = 0, normal -z (out of the cube), starting at the corner (0 0 0)
    [4, 5, 6, 7],  # z = 1
    [0, 8, 1, 5, 4],  # y = 0 (holds the extra point too)
    [3, 7, 6, 2],  # y = 1
    [0, 4, 7, 3],  # x = 0
    [1, 2, 6, 5],  # x = 1
]
CENTRE = np.array([[0.5, 0.5, 0.5]])


def _compact(faces: list[list[int]]) -> tuple[np.ndarray, np.ndarray]:
    offsets = np.cumsum([0] + [len(f) for f in faces])
    return offsets, np.concatenate(faces)


def _cube(coupling: Coupling | None = None, faces=CUBE_FACES, points=CUBE_POINTS, centre=CENTRE):
    offsets, labels = _compact(faces)
    owner = np.zeros(len(faces), int)
    return TetDecomposition(points, offsets, labels, owner, np.array([], int), centre, coupling)


def test_base_point_skips_a_flat_first_tet():
    # bottom face [0 3 2 1 8]: from point 0 the last fan tet (0, 1, 8) is flat -> point 3;
    # side face [0 8 1 5 4]: from 0 the first tet (0, 8, 1) is flat, from 8 none is -> 1
    assert _cube().base_points.tolist() == [1, 0, 1, 0, 0, 0]


def test_positions_are_the_weighted_tet_vertices():
    tets = _cube()
    # face 0 (bottom) with base point 3 (0 1 0): tet 1 is (centre, (0 1 0), (1 1 0), (1 0 0))
    coords = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [0.25] * 4])
    got = tets.positions(coords, np.zeros(5, int), np.zeros(5, int), np.ones(5, int))
    corners = np.array([[0.5, 0.5, 0.5], [0, 1, 0], [1, 1, 0], [1, 0, 0]])
    np.testing.assert_allclose(got[:4], corners, atol=1e-15)
    np.testing.assert_allclose(got[4], corners.mean(axis=0), atol=1e-15)


def test_coupled_face_gets_the_owner_sides_base_point_on_both_sides():
    # the cube's side face y = 0 coupled to a mirror cube at y < 0 (centre (0.5 -0.5 0.5))
    owner_side = Coupling(np.array([2]), np.array([[0.5, -0.5, 0.5]]), np.array([True]))
    assert _cube(owner_side).base_points[2] == 1  # the point (0.5 0 0), as uncoupled
    # the mirror cube holds that face reversed, (a f e d c b): [0 4 5 1 8]
    faces = [list(f) for f in CUBE_FACES]
    faces[2] = [0, 4, 5, 1, 8]
    mirror = CUBE_POINTS * [1, -1, 1]
    other_side = Coupling(np.array([2]), CENTRE, np.array([False]))
    tets = _cube(other_side, faces, mirror, np.array([[0.5, -0.5, 0.5]]))
    base = tets.base_points[2]
    assert base == 4 and faces[2][base] == 8  # re-indexed to the same physical point


@pytest.mark.parametrize(
    ("cell", "face", "pt", "message"),
    [
        (1, 0, 1, "cell 1 is not in the mesh"),
        (0, 6, 1, "tetFace 6 is not in the mesh"),
        (0, 1, 3, "tetPt 3 is not a tet of face 1"),
        (0, 1, 0, "tetPt 0 is not a tet of face 1"),
    ],
)
def test_records_that_do_not_fit_the_mesh_are_refused(cell, face, pt, message):
    with pytest.raises(BarycentricError, match=message):
        _cube().positions(np.full((1, 4), 0.25), np.array([cell]), np.array([face]),
                          np.array([pt]))  # fmt: skip


def test_a_face_of_another_cell_is_refused():
    offsets, labels = _compact(CUBE_FACES)
    two = TetDecomposition(CUBE_POINTS, offsets, labels, np.array([0, 0, 0, 0, 0, 1]),
                           np.array([], int), np.vstack([CENTRE, CENTRE + 1]))  # fmt: skip
    with pytest.raises(BarycentricError, match="face 5 is not a face of cell 0"):
        two.positions(np.full((1, 4), 0.25), np.array([0]), np.array([5]), np.array([1]))


def test_a_mesh_that_does_not_fit_together_is_refused():
    offsets, labels = _compact(CUBE_FACES)
    with pytest.raises(BarycentricError, match="6 faces, 5 owners"):
        TetDecomposition(CUBE_POINTS, offsets, labels, np.zeros(5, int), np.array([], int),
                         CENTRE)  # fmt: skip
    with pytest.raises(BarycentricError, match="point the mesh does not have"):
        TetDecomposition(CUBE_POINTS[:8], offsets, labels, np.zeros(6, int), np.array([], int),
                         CENTRE)  # fmt: skip
