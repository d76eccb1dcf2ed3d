"""Unit tests: polyMesh geometry on handmade cells, time/processor directories, round trips."""

from __future__ import annotations

import foamwrite as fw
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from lptfoam.foam import asciilist as ff
from lptfoam.foam.casedir import (
    common_times,
    is_decomposed,
    latest_time,
    list_processor_dirs,
    list_processor_times,
    list_times,
    time_dir,
)
from lptfoam.foam.polymesh import read_mesh
from lptfoam.foam.stream import FoamReadError
from lptfoam.results import read_cloud_field

# ------------------------------------------------------------------------------- mesh files


def _orient(points, faces, cells_of_face):
    """Reverse faces so that their normal points out of their owner cell."""
    out = []
    for f, c in zip(faces, cells_of_face, strict=True):
        p = points[f]
        n = np.cross(p[1] - p[0], p[2] - p[0])
        if np.dot(n, p.mean(0) - c) < 0:
            f = f[::-1]
        out.append(list(f))
    return out


def write_mesh(d, points, faces, owner, neighbour, binary):
    pm = d / "constant" / "polyMesh"
    pm.mkdir(parents=True)
    note = f"nPoints:{len(points)} nCells:{max(owner + neighbour) + 1}"
    loc = "constant/polyMesh"
    (pm / "points").write_bytes(
        fw.header("vectorField", "points", binary, loc)
        + (fw.binary_list(points, "<f8") if binary else fw.ascii_list(points))
        + fw.END
    )
    if binary:
        offs = np.cumsum([0] + [len(f) for f in faces])
        flat = np.concatenate([np.asarray(f) for f in faces])
        body = fw.binary_list(offs, "<i4") + fw.binary_list(flat, "<i4")
        (pm / "faces").write_bytes(fw.header("faceCompactList", "faces", True, loc) + body + fw.END)
    else:
        lines = []
        for f in faces:  # a face with >10 points is written on several lines
            if len(f) > 10:
                lines.append(f"{len(f)}\n(\n" + "\n".join(map(str, f)) + "\n)")
            else:
                lines.append(f"{len(f)}(" + " ".join(map(str, f)) + ")")
        body = f"\n{len(faces)}\n(\n" + "\n".join(lines) + "\n)\n"
        (pm / "faces").write_bytes(
            fw.header("faceList", "faces", False, loc) + body.encode() + fw.END
        )
    for name, lst in (("owner", owner), ("neighbour", neighbour)):
        arr = np.asarray(lst, np.int32)
        h = fw.header("labelList", name, binary, loc).replace(
            b"    location", f'    note        "{note}";\n    location'.encode()
        )
        body = fw.binary_list(arr, "<i4") if binary else fw.ascii_list(arr, compact=False)
        (pm / name).write_bytes(h + body + fw.END)
    return d


HEX = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 4, 7, 3], [1, 2, 6, 5], [0, 1, 5, 4], [3, 7, 6, 2]]


def _box(lo, hi):
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    return np.array(
        [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)], float)  # fmt: skip


@pytest.mark.parametrize("binary", [False, True])
def test_two_boxes(tmp_path, binary):
    """[0,1]x[0,1]x[0,1] and [1,3]x[0,1]x[0,1] sharing the face x = 1."""
    p = np.vstack([_box((0, 0, 0), (1, 1, 1)), _box((1, 0, 0), (3, 1, 1))[[1, 2, 5, 6]]])
    # points 8..11 = (3,0,0) (3,1,0) (3,0,1) (3,1,1); right box = 1 8 9 2 5 10 11 6
    right = [1, 8, 9, 2, 5, 10, 11, 6]
    rfaces = [[right[i] for i in f] for f in HEX]
    internal = [[1, 2, 6, 5]]  # normal +x: out of owner 0 into neighbour 1
    bfaces = [f for f in HEX if f != [1, 2, 6, 5]] + [f for f in rfaces if set(f) != {1, 2, 5, 6}]
    owner = [0] + [0] * 5 + [1] * 5
    faces = internal + _orient(p, bfaces, [(0.5, 0.5, 0.5)] * 5 + [(2, 0.5, 0.5)] * 5)
    m = read_mesh(write_mesh(tmp_path, p, faces, owner, [1], binary))
    assert m.n_cells == 2 and m.n_faces == 11 and m.n_internal_faces == 1
    np.testing.assert_allclose(m.cell_volumes, [1.0, 2.0], rtol=1e-14)
    np.testing.assert_allclose(m.cell_centres, [[0.5, 0.5, 0.5], [2, 0.5, 0.5]], rtol=1e-14)
    np.testing.assert_allclose(m.face_areas[0], [1, 0, 0], atol=1e-15)


@pytest.mark.parametrize("binary", [False, True])
def test_tet_prism_polygon(tmp_path, binary):
    """Triangle faces (direct formula), a prism and a 12-gon-capped prism (multi-line face)."""
    rng = np.random.default_rng(3)
    tet = rng.uniform(size=(4, 3))
    tfaces = [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]
    k = 12
    ang = np.linspace(0, 2 * np.pi, k, endpoint=False)
    ring = np.c_[np.cos(ang), np.sin(ang), np.zeros(k)] + [5, 0, 0]
    prism = np.vstack([ring, ring + [0, 0, 2]])
    pts = np.vstack([tet, prism])
    o = 4
    pfaces = [list(range(o, o + k)), list(range(o + k, o + 2 * k))]
    pfaces += [[o + i, o + (i + 1) % k, o + k + (i + 1) % k, o + k + i] for i in range(k)]
    faces = _orient(pts, tfaces, [tet.mean(0)] * 4) + _orient(
        pts, pfaces, [prism.mean(0)] * len(pfaces)
    )
    owner = [0] * 4 + [1] * len(pfaces)
    d = write_mesh(tmp_path, pts, faces, owner, [], binary)
    m = read_mesh(d)
    vol_tet = abs(np.linalg.det(tet[1:] - tet[0])) / 6
    area = 0.5 * k * np.sin(2 * np.pi / k)
    np.testing.assert_allclose(m.cell_volumes, [vol_tet, 2 * area], rtol=1e-13)
    np.testing.assert_allclose(m.cell_centres[0], tet.mean(0), rtol=1e-13)
    np.testing.assert_allclose(m.cell_centres[1], [5, 0, 1], atol=1e-13)


def test_mesh_inconsistent(tmp_path):
    p = _box((0, 0, 0), (1, 1, 1))
    d = write_mesh(tmp_path, p, HEX, [0] * 6, [], False)
    owner = d / "constant" / "polyMesh" / "owner"
    owner.write_bytes(owner.read_bytes().replace(b"nCells:1", b"nCells:2"))
    with pytest.raises(FoamReadError, match="nCells"):
        read_mesh(d)


# ------------------------------------------------------------------------------- times


def test_times(tmp_path):
    for name in ["0", "0.005", "1e-05", "0.1", "10", "2", "constant", "system", "inf", "VTK"]:
        (tmp_path / name).mkdir()
    (tmp_path / "3").write_text("a file, not a time")
    names = [n for _, n in list_times(tmp_path)]
    assert names == ["0", "1e-05", "0.005", "0.1", "2", "10"]
    assert latest_time(tmp_path) == (10.0, "10")
    assert time_dir(tmp_path, 1e-5).name == "1e-05" and time_dir(tmp_path, "0.1").name == "0.1"
    assert not is_decomposed(tmp_path)
    assert list_processor_times(tmp_path) == []


def test_processor_dirs(tmp_path):
    for i in (0, 1, 2, 10):
        for t in ("0", "0.5", "1") if i != 2 else ("0", "0.5"):
            (tmp_path / f"processor{i}" / t).mkdir(parents=True)
    (tmp_path / "0").mkdir()
    assert [p.name for p in list_processor_dirs(tmp_path)] == [
        "processor0", "processor1", "processor2", "processor10"]  # fmt: skip
    assert list_processor_times(tmp_path) == [(0.0, "0"), (0.5, "0.5")]
    assert latest_time(tmp_path) == (0.5, "0.5")
    assert latest_time(tmp_path, processor=False) == (0.0, "0")


def test_collated_unsupported(tmp_path):
    (tmp_path / "processors4").mkdir()
    with pytest.raises(NotImplementedError):
        list_processor_dirs(tmp_path)


def test_collated_is_no_decomposition_to_the_runner(tmp_path):
    """The runner lists processor folders with refuse_collated=False: a collated case runs as
    a serial one instead of failing on NotImplementedError."""
    (tmp_path / "processors4" / "0").mkdir(parents=True)
    assert list_processor_dirs(tmp_path, refuse_collated=False) == []
    (tmp_path / "processor1").mkdir()
    assert list_processor_dirs(tmp_path, refuse_collated=False) == [tmp_path / "processor1"]


def test_common_times_of_folders(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    for d, times in ((a, ("0", "0.5", "1")), (b, ("0.5", "1", "2"))):
        for t in times:
            (d / t).mkdir(parents=True)
    assert common_times([a, b]) == [(0.5, "0.5"), (1.0, "1")]
    assert common_times([a, tmp_path / "missing"]) == []  # a missing folder has no times
    assert common_times([]) == []


# ----------------------------------------------------------------- property: round trips

floats = st.floats(allow_nan=False, allow_infinity=False, width=64)


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    arr=hnp.arrays(
        np.float64, st.tuples(st.integers(0, 30), st.sampled_from([1, 3])), elements=floats
    ),
    prec=st.sampled_from([6, 8, 12, 17]),
    binary=st.booleans(),
    backend=st.sampled_from(["c", "pandas", "numpy"]),
)
def test_property_roundtrip(tmp_path_factory, arr, prec, binary, backend):
    kind = "scalar" if arr.shape[1] == 1 else "vector"
    v = arr[:, 0] if kind == "scalar" else arr
    path = tmp_path_factory.mktemp("rt") / "f"
    fw.cloud_field(path, v, kind, binary, prec=prec)
    if binary:
        want = v
    else:  # what OpenFOAM's text holds: the values printed with `prec` digits
        want = np.vectorize(lambda x: float(f"{x:.{prec}g}"), otypes=[float])(v)
        want = want.reshape(v.shape)
    ff.use_ascii_backend(backend)
    min_bytes, ff.PANDAS_MIN_BYTES = ff.PANDAS_MIN_BYTES, 0
    try:
        got = read_cloud_field(path)
    finally:
        ff.use_ascii_backend(None)
        ff.PANDAS_MIN_BYTES = min_bytes
    np.testing.assert_array_equal(got, want)


def test_cell_zones_ascii_and_malformed(tmp_path):
    from lptfoam.foam.polymesh import read_cell_zones

    hdr = fw.header("regIOobject", "cellZones", False)
    p = tmp_path / "cellZones"
    ok = b"3\n(\nbed\n{\n    type cellZone;\ncellLabels List<label> 3(4 5 6);\n}\n" \
         b"top { type cellZone; flags List<bool> 2{0}; cellLabels 0(); }\n" \
         b"bed(2) { cellLabels List<label> 1(7); inGroups List<word> 1(g); }\n)\n"  # fmt: skip
    p.write_bytes(hdr + ok + fw.END)
    got = read_cell_zones(p)
    assert list(got) == ["bed", "top", "bed(2)"] and got["bed"].tolist() == [4, 5, 6]
    assert not len(got["top"]) and got["bed(2)"].tolist() == [7]
    for bad in (
        b"3\n(\nbed { type cellZone; cellLabels List<label> 1(4); }\n)\n",  # count
        b"1\n(\nbed { type cellZone; }\n)\n",  # no cellLabels
        b"1\n(\nbed { type cellZone; cellLabels List<scalar> 1(4); }\n)\n",
        b"1\n(\nbed { type cellZone; cellLabels List<label> 2(4); }\n)\n",  # short list
        b"2\n(\nbed { cellLabels 1(4); }\nbed { cellLabels 1(5); }\n)\n",  # twice
    ):
        p.write_bytes(hdr + bad + fw.END)
        with pytest.raises(FoamReadError):
            read_cell_zones(p)
