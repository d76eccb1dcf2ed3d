"""lptfoam.results against files written by OpenFOAM v1912 itself (see conftest.foam_runs)."""

from __future__ import annotations

import gzip
import shutil

import numpy as np
import pytest
from foamlib import FoamFile

from lptfoam.foam.casedir import latest_time, list_processor_times, list_times
from lptfoam.foam.polymesh import read_mesh
from lptfoam.foam.tokens import read_header
from lptfoam.results import (
    RaggedField,
    list_clouds,
    read_barycentric,
    read_cloud,
    read_cloud_decomposed,
    read_cloud_field,
    read_cloud_properties,
    read_internal_field,
    read_positions,
)
from lptfoam.results.lagrangian import list_cloud_fields

pytestmark = pytest.mark.openfoam

EULER = ["alpha.air", "U.air", "p", "kinematicCloud:UCoeff", "kinematicCloud:UTrans"]
RAGGED = [
    "collisionRecordsPairAccessed",
    "collisionRecordsPairData",
    "collisionRecordsPairOrigIdOfOther",
    "collisionRecordsPairOrigProcOfOther",
    "collisionRecordsWallAccessed",
    "collisionRecordsWallData",
    "collisionRecordsWallPRel",
]


def cloud_dir(run, t):
    return run.case / t / "lagrangian" / "kinematicCloud"


def assert_printed_equal(a, b, prec):
    """ASCII ``a`` equals binary ``b`` to ``prec`` significant digits.

    The two runs are separate processes; they agree bit-for-bit on the printed digits except
    for round-off noise (e.g. 1e-24 vs 0 in a component of order 1e-1), hence the tiny
    absolute term scaled by the field's magnitude.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    scale = np.abs(b).max() if b.size else 0.0
    tol = 0.5 * 10.0 ** (1 - prec) * np.abs(b) * (1 + 1e-9) + 1e-12 * scale
    bad = np.abs(a - b) > tol
    assert not bad.any(), (a[bad][:5], b[bad][:5])


# --------------------------------------------------------------------------- lagrangian


@pytest.mark.parametrize("name", ["column_ascii", "column_binary", "dpm_ascii", "dpm_binary"])
def test_every_lagrangian_file_reads(foam_runs, name):
    run = foam_runs[name]
    t = latest_time(run.case)[1]
    n = run.nparcels
    assert n > 0
    cdir = cloud_dir(run, t)
    assert read_cloud_properties(run.case / t) == {"processor0": n}  # nothing escaped yet
    files = list_cloud_fields(cdir)
    assert "positions" in files and "coordinates" in files
    for f in files:
        if f == "positions":
            x, c = read_positions(cdir / f)
            assert x.shape == (n, 3) and c.shape == (n,) and c.dtype == np.int32
        elif f == "coordinates":
            b, c, tf, tp = read_barycentric(cdir / f)
            assert b.shape == (n, 4)
            np.testing.assert_allclose(b.sum(axis=1), 1.0, atol=1e-6)
            np.testing.assert_array_equal(c, read_positions(cdir / "positions")[1])
            assert (tf >= 0).all() and (tp >= 1).all()
        else:
            a = read_cloud_field(cdir / f)
            assert len(a) == n, f
            if f in RAGGED:
                assert isinstance(a, RaggedField)
            else:
                assert isinstance(a, np.ndarray)
    cloud = read_cloud(run.case / t)
    assert all(len(v) == n for v in cloud.values())
    np.testing.assert_array_equal(np.sort(cloud["origId"]), np.arange(n))
    mesh = read_mesh(run.case)
    assert cloud["cell"].min() >= 0 and cloud["cell"].max() < mesh.n_cells


@pytest.mark.parametrize("kind", ["column", "dpm"])
def test_ascii_equals_binary_to_printed_precision(foam_runs, kind):
    a_run, b_run = foam_runs[f"{kind}_ascii"], foam_runs[f"{kind}_binary"]
    prec = a_run.write_precision
    ta, tb = latest_time(a_run.case), latest_time(b_run.case)
    assert ta == tb
    fields = [f for f in list_cloud_fields(cloud_dir(b_run, tb[1])) if f != "coordinates"]
    a = read_cloud(a_run.case / ta[1], fields=fields)
    b = read_cloud(b_run.case / tb[1], fields=fields)
    assert list(a) == list(b)
    for k in a:
        x, y = a[k], b[k]
        if isinstance(x, RaggedField):
            np.testing.assert_array_equal(x.offsets, y.offsets)
            x, y = x.values, y.values
        if np.asarray(x).dtype.kind in "iu":
            np.testing.assert_array_equal(x, y, err_msg=k)
        else:
            assert_printed_equal(x, y, prec)
    for f in EULER:
        assert_printed_equal(
            read_internal_field(a_run.case / ta[1] / f),
            read_internal_field(b_run.case / tb[1] / f),
            prec,
        )


def test_compact_uniform_form(foam_runs):
    run = foam_runs["column_ascii"]
    cdir = cloud_dir(run, "0.01")
    n = run.nparcels
    assert (cdir / "d").read_bytes().count(f"{n}{{0.0003}}".encode()) == 1
    assert (cdir / "nParticle").read_bytes().count(f"{n}{{750}}".encode()) == 1
    np.testing.assert_array_equal(read_cloud_field(cdir / "d"), np.full(n, 3e-4))
    np.testing.assert_array_equal(read_cloud_field(cdir / "typeId"), np.full(n, -1, np.int32))
    b = read_cloud_field(cloud_dir(foam_runs["column_binary"], "0.01") / "d")
    np.testing.assert_array_equal(b, np.full(n, 3e-4))  # binary: written in full


@pytest.mark.parametrize("name", ["column_binary", "dpm_binary"])
def test_binary_bit_exact_against_foamlib(foam_runs, name):
    run = foam_runs[name]
    t = latest_time(run.case)[1]
    cdir = cloud_dir(run, t)
    for f in list_cloud_fields(cdir):
        if f in ("positions", "coordinates") or f in RAGGED:
            continue
        ours = read_cloud_field(cdir / f)
        theirs = np.asarray(FoamFile(cdir / f)[None])
        assert ours.dtype == theirs.dtype or ours.dtype.kind == theirs.dtype.kind
        np.testing.assert_array_equal(ours, theirs, err_msg=f)
    for f in EULER:
        ff = FoamFile(run.case / t / f)
        theirs = (
            ff["value"]
            if "::Internal" in read_header(run.case / t / f).class_name
            else (ff["internalField"])
        )
        np.testing.assert_array_equal(read_internal_field(run.case / t / f), np.asarray(theirs))


def test_binary_positions_independent_decode(foam_runs):
    """positions against a hand decode of the record bytes ("\\n(" 3*f8 i4 ")")."""
    run = foam_runs["dpm_binary"]
    p = cloud_dir(run, latest_time(run.case)[1]) / "positions"
    raw = p.read_bytes()
    n = run.nparcels
    start = raw.index(b"\n%d\n(" % n) + len(b"\n%d\n(" % n)
    x = np.empty((n, 3))
    c = np.empty(n, np.int64)
    for i in range(n):
        rec = raw[start + 31 * i : start + 31 * (i + 1)]
        assert rec[:2] == b"\n(" and rec[30:] == b")"
        x[i] = np.frombuffer(rec[2:26], "<f8")
        c[i] = int.from_bytes(rec[26:30], "little", signed=True)
    assert raw[start + 31 * n : start + 31 * n + 2] == b"\n)"
    xo, co = read_positions(p)
    np.testing.assert_array_equal(xo, x)
    np.testing.assert_array_equal(co, c)


def test_collision_records(foam_runs):
    for name in ("dpm_ascii", "dpm_binary"):
        run = foam_runs[name]
        t = latest_time(run.case)[1]
        cloud = read_cloud(run.case / t, fields=RAGGED + ["origId"])
        pair_other = cloud["collisionRecordsPairOrigIdOfOther"]
        assert pair_other.counts.max() >= 2  # parcels of a triple touch two others
        assert (cloud["collisionRecordsWallData"].counts > 0).sum() >= 10
        assert cloud["collisionRecordsPairData"].values.shape[1] == 3
        for k in RAGGED:
            assert len(cloud[k]) == run.nparcels
        # the pair partners are each other's partners
        me = np.repeat(cloud["origId"], pair_other.counts)
        pairs = set(zip(me.tolist(), pair_other.values.tolist(), strict=True))
        assert all((b, a) in pairs for a, b in pairs)
    hdr = read_header(cloud_dir(foam_runs["dpm_binary"], t) / "collisionRecordsPairData")
    assert hdr.class_name == "vectorFieldCompactField"
    hdr = read_header(cloud_dir(foam_runs["dpm_ascii"], t) / "collisionRecordsPairData")
    assert hdr.class_name == "vectorFieldField"


# ----------------------------------------------------------------------------- gzip


def test_write_compression_run(foam_runs):
    run = foam_runs["column_gz"]
    cdir = cloud_dir(run, "0.005")
    names = sorted(p.name for p in cdir.iterdir())
    assert names and all(n.endswith(".gz") for n in names)
    gz = read_cloud(run.case / "0.005")
    assert len(gz["positions"]) == run.nparcels
    ref = read_cloud(foam_runs["column_ascii"].case / "0.005")
    assert list(gz) == list(ref)
    for k in gz:
        if gz[k].dtype.kind == "f":
            assert_printed_equal(gz[k], ref[k], 8)
        else:
            np.testing.assert_array_equal(gz[k], ref[k])
    for f in EULER:
        assert (run.case / "0.005" / (f + ".gz")).exists()
        assert_printed_equal(
            read_internal_field(run.case / "0.005" / f),
            read_internal_field(foam_runs["column_ascii"].case / "0.005" / f),
            8,
        )


def test_gzip_copy_identical(foam_runs, tmp_path):
    """The same OpenFOAM files gzipped: bit-identical results."""
    src = foam_runs["column_ascii"].case / "0.01"
    dst = tmp_path / "0.01"
    cd = dst / "lagrangian" / "kinematicCloud"
    cd.mkdir(parents=True)
    for p in (src / "lagrangian" / "kinematicCloud").iterdir():
        (cd / (p.name + ".gz")).write_bytes(gzip.compress(p.read_bytes(), 1))
    for f in EULER:
        (dst / (f + ".gz")).write_bytes(gzip.compress((src / f).read_bytes(), 1))
    a, b = read_cloud(src), read_cloud(dst)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    for f in EULER:
        np.testing.assert_array_equal(read_internal_field(src / f), read_internal_field(dst / f))


# ----------------------------------------------------------------------------- parallel


@pytest.mark.parametrize("fmt", ["binary", "ascii"])
def test_decomposed(foam_runs, fmt):
    name = "column_parallel" + ("_ascii" if fmt == "ascii" else "")
    par, recon = foam_runs[name], foam_runs[f"{name}_recon"]
    serial = foam_runs[f"column_{fmt}"]
    assert [t for _, t in list_times(par.case)] == ["0"]
    assert [t for _, t in list_processor_times(par.case)] == ["0", "0.005", "0.01"]
    assert latest_time(par.case) == (0.01, "0.01")
    cloud = read_cloud(par.case / "0.01")  # auto-detected: only processor*/0.01 exists
    n = par.nparcels
    assert n == serial.nparcels
    assert all(len(v) == n for v in cloud.values())
    props = read_cloud_properties(par.case / "0.01")
    assert set(props) == {"processor0", "processor1"} and sum(props.values()) == n
    same = read_cloud_decomposed(par.case, "0.01", "kinematicCloud")
    for k in cloud:
        np.testing.assert_array_equal(cloud[k], same[k])
    ref = read_cloud(recon.case / "0.01")
    assert list(ref) == list(cloud) and len(ref["positions"]) == n
    key = lambda c: np.lexsort((c["origId"], c["origProcId"]))  # noqa: E731
    i, j = key(cloud), key(ref)
    for k in cloud:
        if k == "positions":  # reconstructPar recomputes positions from barycentric coords
            # (ASCII: and prints them again with the tutorial's writePrecision 8)
            atol = 1e-12 if fmt == "binary" else 1e-7 * np.abs(cloud[k]).max()
            np.testing.assert_allclose(cloud[k][i], ref[k][j], rtol=0, atol=atol)
        elif k == "cell":  # cell numbers are per-processor
            continue
        else:
            np.testing.assert_array_equal(cloud[k][i], ref[k][j], err_msg=k)
    # processor cell -> global cell via the decomposition's cellProcAddressing
    assert set(np.unique(cloud["origProcId"])) <= {0, 1}


def test_decomposed_missing_processor_cloud(foam_runs, tmp_path):
    """A processor without parcels has no lagrangian directory: it contributes nothing."""
    case = tmp_path / "case"
    shutil.copytree(foam_runs["column_parallel"].case, case, ignore=shutil.ignore_patterns("0.005"))
    shutil.rmtree(case / "processor1" / "0.01" / "lagrangian")
    full = read_cloud(foam_runs["column_parallel"].case / "0.01", fields=["d"])
    part = read_cloud(case / "0.01", fields=["d"])
    n0 = len(read_cloud_decomposed(case, "0.01", fields=["d"])["d"])
    assert len(part["d"]) == n0 < len(full["d"])
    assert list_clouds(case / "processor0" / "0.01") == ["kinematicCloud"]


# --------------------------------------------------------------------------------- mesh


@pytest.mark.parametrize("name", ["mesh_ascii", "mesh_binary"])
def test_mesh_against_openfoam(foam_runs, name):
    mesh = read_mesh(foam_runs[name].case)
    ref = foam_runs["mesh_binary"].case / "0"
    C = read_internal_field(ref / "C", n_cells=mesh.n_cells)
    V = read_internal_field(ref / "V", n_cells=mesh.n_cells)
    assert mesh.n_cells == 6 * 5 * 4
    assert np.ptp(V) / V.mean() > 1.0  # graded: volumes differ a lot
    # bit-identical: the same operations in the same order as primitiveMesh
    np.testing.assert_array_equal(mesh.cell_volumes, V)
    np.testing.assert_array_equal(mesh.cell_centres, C)


def test_mesh_of_the_runs(foam_runs):
    a, b = read_mesh(foam_runs["column_ascii"].case), read_mesh(foam_runs["column_binary"].case)
    assert a.n_cells == b.n_cells == 40
    np.testing.assert_array_equal(a.face_offsets, b.face_offsets)
    np.testing.assert_array_equal(a.face_points, b.face_points)
    np.testing.assert_allclose(a.cell_volumes.sum(), 0.0184**2 * 0.3, rtol=1e-6)
    d = read_mesh(foam_runs["dpm_binary"].case)
    assert d.n_cells == 5400
    np.testing.assert_allclose(d.cell_volumes.sum(), 0.015 * 0.15 * 0.45, rtol=1e-12)
    p0 = read_mesh(foam_runs["column_parallel"].case / "processor0")
    p1 = read_mesh(foam_runs["column_parallel"].case / "processor1")
    assert p0.n_cells + p1.n_cells == 40


# ---------------------------------------------------------------------------- cell zones

_BLOCKS = """FoamFile {{ version 2.0; format ascii; class dictionary; object blockMeshDict; }}
vertices ( (0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 0.4) (1 0 0.4) (1 1 0.4) (0 1 0.4)
           (0 0 1) (1 0 1) (1 1 1) (0 1 1) );
blocks ( hex (0 1 2 3 4 5 6 7) lower (3 2 2) simpleGrading (1 1 1)
         hex (4 5 6 7 8 9 10 11) upper (3 2 3) simpleGrading (1 1 1) );
boundary ( walls {{ type wall; faces ( (0 3 2 1) (8 9 10 11) (0 1 5 4) (4 5 9 8) (1 2 6 5)
  (5 6 10 9) (2 3 7 6) (6 7 11 10) (3 0 4 7) (7 4 8 11) ); }} );
"""


_TOPOSET = """FoamFile {{ version 2.0; format ascii; class dictionary; object topoSetDict; }}
actions (
  {{ name nothing; type cellSet; action new; source boxToCell; box (5 5 5) (6 6 6); }}
  {{ name bed(1); type cellSet; action new; source boxToCell; box (0 0 0) (1 1 0.4); }}
);
"""


def _zoned_mesh(tmp_path, of_env, tutorials, fmt: str, topo_set: bool = False):
    """The two-block mesh in ``fmt`` (blockMesh; with ``topo_set`` also topoSet and
    setsToZones); returns the case folder."""
    import subprocess

    case = tmp_path / "zones"
    shutil.copytree(tutorials / "MPPICFoam" / "column" / "system", case / "system")
    cd = case / "system" / "controlDict"
    cd.write_text(cd.read_text().replace("writeFormat     ascii;", f"writeFormat     {fmt};"))
    (case / "system" / "blockMeshDict").write_text(_BLOCKS.format())
    apps = [["blockMesh"]]
    if topo_set:
        (case / "system" / "topoSetDict").write_text(_TOPOSET.format())
        apps += [["topoSet"], ["setsToZones", "-noFlipMap"]]
    for app in apps:
        subprocess.run(app, cwd=case, env=of_env, check=True, capture_output=True)
    return case


@pytest.mark.parametrize("fmt", ["ascii", "binary"])
def test_cell_zones_of_blockmesh(tmp_path, of_env, tutorials, fmt):
    # blockMesh names each block's cells as a cellZone; the zones are checked against the
    # cell centres (lower block: z < 0.4) computed from the mesh itself
    from lptfoam.foam.polymesh import read_cell_zones

    case = _zoned_mesh(tmp_path, of_env, tutorials, fmt)
    zones_file = case / "constant" / "polyMesh" / "cellZones"
    assert (b"format      binary;" in zones_file.read_bytes()) == (fmt == "binary")
    zones = read_cell_zones(zones_file)
    z = read_mesh(case).cell_centres[:, 2]
    assert sorted(zones) == ["lower", "upper"]
    assert sorted(zones["lower"].tolist()) == np.flatnonzero(z < 0.4).tolist()
    assert sorted(zones["upper"].tolist()) == np.flatnonzero(z > 0.4).tolist()
    assert read_cell_zones(case / "constant" / "polyMesh" / "noSuchFile") == {}


@pytest.mark.parametrize("fmt", ["ascii", "binary"])
def test_cell_zones_from_topo_set(tmp_path, of_env, tutorials, fmt):
    # topoSet + setsToZones as users make them: an empty zone (v1912 writes "cellLabels 0();"
    # or, binary, "cellLabels 0;" without List<label>) and a name with parentheses
    from lptfoam.foam.polymesh import read_cell_zones

    case = _zoned_mesh(tmp_path, of_env, tutorials, fmt, topo_set=True)
    zones = read_cell_zones(case / "constant" / "polyMesh" / "cellZones")
    z = read_mesh(case).cell_centres[:, 2]
    assert sorted(zones) == ["bed(1)", "lower", "nothing", "upper"]
    assert len(zones["nothing"]) == 0
    assert sorted(zones["bed(1)"].tolist()) == np.flatnonzero(z < 0.4).tolist()
