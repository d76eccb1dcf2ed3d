"""Fill positions (box, cylinder, random, lattice, no overlap) and the blockMesh layout."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "models"))
from conformance_scenes import BASE, merge, plan_for, scene_with  # noqa: E402

from lptfoam.case.context import build_context  # noqa: E402
from lptfoam.case.positions import FillError, fill_box, fill_cylinder  # noqa: E402
from lptfoam.case.render import templates_dir  # noqa: E402
from lptfoam.case.writer import render_files  # noqa: E402
from lptfoam.scene import parse_scene  # noqa: E402


def min_gap(points: np.ndarray) -> float:
    dist, _ = cKDTree(points).query(points, k=2)
    return float(dist[:, 1].min())


@pytest.mark.parametrize("arrangement", ["random", "lattice"])
def test_fills_are_reproducible_and_inside(arrangement):
    a = fill_box((0, 0, 0), (1, 2, 3), 500, arrangement, seed=7)
    b = fill_box((0, 0, 0), (1, 2, 3), 500, arrangement, seed=7)
    c = fill_box((0, 0, 0), (1, 2, 3), 500, arrangement, seed=8)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert a.shape == (500, 3)
    assert np.all(a >= 0) and np.all(a <= (1, 2, 3))


@pytest.mark.parametrize("arrangement", ["random", "lattice"])
def test_cylinder_fill_stays_in_the_cylinder(arrangement):
    base, tip, r = np.array([0.1, 0.2, 0.0]), np.array([0.1, 0.2, 0.5]), 0.05
    p = fill_cylinder(tuple(base), tuple(tip), r, 800, arrangement, seed=3)
    assert p.shape == (800, 3)
    radial = np.hypot(p[:, 0] - 0.1, p[:, 1] - 0.2)
    assert radial.max() <= r + 1e-12 and p[:, 2].min() >= 0 and p[:, 2].max() <= 0.5


def test_tilted_cylinder():
    p = fill_cylinder((0, 0, 0), (1, 1, 0), 0.1, 300, "random", seed=1)
    axis = np.array([1, 1, 0]) / math.sqrt(2)
    h = p @ axis
    radial = np.linalg.norm(p - h[:, None] * axis, axis=1)
    assert radial.max() <= 0.1 + 1e-12 and h.min() >= 0 and h.max() <= math.sqrt(2)


@pytest.mark.parametrize("arrangement", ["random", "lattice"])
def test_no_overlap_for_colliding_particles(arrangement):
    d = 1e-3
    n = int(0.2 * 1e-6 / (math.pi * d**3 / 6))  # volume fraction 0.2 in a 1 cm cube
    p = fill_box((0, 0, 0), (0.01, 0.01, 0.01), n, arrangement, seed=2, min_distance=d)
    assert len(p) == n
    assert min_gap(p) >= d * (1 - 1e-9)
    assert p.min() >= d / 2 - 1e-12 and p.max() <= 0.01 - d / 2 + 1e-12  # clear of the faces


def test_random_fill_beyond_jamming_is_refused():
    d = 1e-3
    n = int(0.5 * 1e-6 / (math.pi * d**3 / 6))
    with pytest.raises(FillError, match="lattice"):
        fill_box((0, 0, 0), (0.01, 0.01, 0.01), n, "random", seed=2, min_distance=d)


def test_lattice_beyond_simple_cubic_is_refused():
    d = 1e-3
    n = int(0.6 * 1e-6 / (math.pi * d**3 / 6))
    with pytest.raises(FillError, match="overlap"):
        fill_box((0, 0, 0), (0.01, 0.01, 0.01), n, "lattice", seed=2, min_distance=d)


def test_overlapping_fill_is_a_scene_error_not_an_openfoam_one():
    scene = scene_with({
        "particles": {"diameter": 2e-3},
        "injection": [{"kind": "fill", "volume_fraction": 0.5, "arrangement": "random",
                       "region": {"min": [0, 0, 0], "max": [0.02, 0.02, 0.02]}}],
        "model": {"collisions": "pairCollision"},
    }, "DPMFoam")  # fmt: skip
    with pytest.raises(ValueError, match=r"injection\[0\].*jams"):
        build_context(scene, plan_for(scene))


def test_graded_min_cell_size():
    data = merge(BASE, {"domain": {"cells": [4, 10, 4], "grading": [1.0, {"symmetric": 4.0}, 3.0]}})
    dom = parse_scene(data).domain
    sizes = dom.cell_sizes(1)
    assert sum(sizes) == pytest.approx(0.02)
    assert sizes[4] / sizes[0] == pytest.approx(4.0)  # centre / wall
    assert sizes[0] == pytest.approx(sizes[-1])
    z = dom.cell_sizes(2)
    assert z[-1] / z[0] == pytest.approx(3.0)
    assert dom.min_cell_size == pytest.approx(min(sizes))


def test_single_block_without_zones_and_zone_blocks_keep_the_cells():
    plain = scene_with({"domain": {"cells": [4, 4, 8]}}, "MPPICFoam")
    mesh = build_context(plain, plan_for(plain)).variables["mesh"]
    assert len(mesh["blocks"]) == 1 and mesh["blocks"][0]["cells"] == (4, 4, 8)
    zoned = scene_with({
        "domain": {"cells": [4, 4, 8]},
        "injection": [{"kind": "cell_zone", "zone": "bed", "volume_fraction": 0.01,
                       "region": {"min": [0.005, 0.0, 0.0], "max": [0.015, 0.02, 0.01]}}],
    }, "MPPICFoam")  # fmt: skip
    mesh = build_context(zoned, plan_for(zoned)).variables["mesh"]
    cells = sum(math.prod(b["cells"]) for b in mesh["blocks"])
    assert cells == 4 * 4 * 8
    zone_cells = sum(math.prod(b["cells"]) for b in mesh["blocks"] if b["zone"] == "bed")
    assert zone_cells == 2 * 4 * 2
    for p in mesh["patches"]:  # every boundary face of every block is in a patch
        assert p["faces"]
    n_faces = sum(len(p["faces"]) for p in mesh["patches"])
    assert n_faces == 6 * len(mesh["blocks"]) - _internal(mesh)


def _internal(mesh: dict) -> int:
    faces = [frozenset(f) for b in mesh["blocks"] for f in _hex_faces(b["vertices"])]
    return sum(1 for f in faces if faces.count(f) > 1)


def _hex_faces(v: tuple[int, ...]) -> list[tuple[int, ...]]:
    idx = [(0, 4, 7, 3), (1, 2, 6, 5), (0, 1, 5, 4), (3, 7, 6, 2), (0, 3, 2, 1), (4, 5, 6, 7)]
    return [tuple(v[i] for i in f) for f in idx]


def test_templates_never_bypass_the_formatter():
    for path in templates_dir().rglob("*.j2"):
        text = path.read_text()
        assert "|safe" not in text.replace(" ", "") and "{% raw" not in text, path


def test_every_written_value_is_formatted():
    """No Python repr (quotes, None, brackets) leaks into a dictionary."""
    scene = scene_with({"model": {"cloud_functions": ["voidFraction", {
        "type": "patchPostProcessing", "patches": ["outlet"]}]}}, "DPMFoam")  # fmt: skip
    files = render_files(build_context(scene, plan_for(scene)))
    for name, text in files.items():
        if name.startswith("All"):
            continue
        body = text.split("// * * *", 1)[-1]
        for bad in ("None", "True", "False", "'", "{'", "[("):
            assert bad not in body, (name, bad)
