"""Unit tests of lptfoam.results on small handwritten files (no OpenFOAM needed)."""

from __future__ import annotations

import gzip

import foamwrite as fw
import numpy as np
import pytest

from lptfoam.foam import asciilist as ff
from lptfoam.foam import cparse, pdtable
from lptfoam.foam.stream import FoamReadError
from lptfoam.foam.tokens import read_header
from lptfoam.results import (
    RaggedField,
    read_barycentric,
    read_cloud,
    read_cloud_field,
    read_internal_field,
    read_positions,
)


@pytest.fixture(params=["c", "c-threads", "pandas", "pandas-threads", "pandas-read_csv", "numpy"])
def backend(request, monkeypatch):
    """Run a test with each ASCII backend: the compiled parser, the pandas fast path (reused
    C parsers), through the public pandas.read_csv only, and the numpy fallback; "-threads":
    on threads and tiny pieces (so that even small lists are cut into many pieces parsed in
    parallel)."""
    name = request.param.split("-")[0]
    if name == "c" and not cparse.available():
        pytest.fail(f"the compiled parser is not built: {cparse.library_path()}")
    ff.use_ascii_backend(name)
    if name == "pandas":
        monkeypatch.setattr(ff, "PANDAS_MIN_BYTES", 0)  # small test files too
        monkeypatch.setattr(pdtable, "_reuse_ok", False if request.param.endswith("csv") else None)
        pdtable._local.engines.clear()  # no parser state carried between tests
    if request.param.endswith("threads"):
        monkeypatch.setattr(ff, "ASCII_CHUNK", 2048)
        monkeypatch.setattr(ff, "THREADS_MIN_BYTES", 0)
        monkeypatch.setattr(ff, "ASCII_THREADS", 2)
    yield request.param
    ff.use_ascii_backend(None)


RNG = np.random.default_rng(42)


# ---------------------------------------------------------------------------------- headers


def test_header_and_arch(tmp_path):
    p = fw.cloud_field(tmp_path / "d", np.arange(3.0), "scalar", binary=True)
    h = read_header(p)
    assert h.is_binary and h.class_name == "scalarField" and h.object_name == "d"
    assert h.label_dtype() == np.dtype("<i4") and h.scalar_dtype() == np.dtype("<f8")


def test_missing_header(tmp_path):
    p = tmp_path / "x"
    p.write_bytes(b"3(1 2 3)\n")
    with pytest.raises(FoamReadError, match="FoamFile"):
        read_cloud_field(p)


def test_unknown_class(tmp_path):
    p = tmp_path / "x"
    p.write_bytes(fw.header("boolField", "x", False) + b"3(1 0 1)\n")
    with pytest.raises(FoamReadError, match="unsupported"):
        read_cloud_field(p)


def test_error_carries_path_and_reason(tmp_path):
    p = tmp_path / "d"
    p.write_bytes(fw.header("scalarField", "d", False) + b"3(1 2)\n")
    with pytest.raises(FoamReadError) as ei:
        read_cloud_field(p)
    assert ei.value.path == str(p) and "3" in ei.value.reason


# ------------------------------------------------------------------------ flat lagrangian


@pytest.mark.parametrize("n", [0, 1, 2, 10, 11, 57])
@pytest.mark.parametrize("kind", ["scalar", "vector", "label", "symmTensor"])
@pytest.mark.parametrize("binary", [False, True])
def test_roundtrip_flat(tmp_path, backend, n, kind, binary):
    ncomp = {"scalar": 1, "vector": 3, "label": 1, "symmTensor": 6}[kind]
    if kind == "label":
        v = RNG.integers(-(2**31), 2**31 - 1, n).astype(np.int32)
    else:
        v = RNG.standard_normal((n, ncomp)) * 10.0 ** RNG.integers(-300, 300, (n, ncomp))
        v = v[:, 0] if ncomp == 1 else v
    p = fw.cloud_field(tmp_path / "f", v, kind, binary)
    a = read_cloud_field(p)
    assert a.dtype == (np.int32 if kind == "label" else np.float64)
    assert a.shape == v.shape
    np.testing.assert_array_equal(a, v)


@pytest.mark.parametrize(
    "body, expect",
    [
        (b"\n2873{0.0003}\n", np.full(2873, 0.0003)),
        (b"\n5{-1}\n", np.full(5, -1, np.int32)),
        (b"\n4{(1 -2 3e-5)}\n", np.tile([1.0, -2.0, 3e-5], (4, 1))),
        (b"\n0()\n", np.empty(0)),
        (b"\n3(1 2 3)\n", np.array([1.0, 2, 3])),
        (b"\n2((1 2 3) (4 5 6))\n", np.array([[1.0, 2, 3], [4, 5, 6]])),
        (b"\n(\n(1 2 3)\n(4 5 6)\n)\n", np.array([[1.0, 2, 3], [4, 5, 6]])),  # no size
        (b"\n3\n(\n1\tnan\n-inf\n)\n", np.array([1.0, np.nan, -np.inf])),
        (b"\n2\n(\n(  1   2 3 )\n(4\t5 6)\n)\n", np.array([[1.0, 2, 3], [4, 5, 6]])),
        (
            b"\n2\n(\n(1 nan 3)\n(-inf -nan 6)\n)\n",
            np.array([[1.0, np.nan, 3], [-np.inf, np.nan, 6]]),
        ),
    ],
)
def test_ascii_forms(tmp_path, backend, body, expect):
    kind = "label" if expect.dtype.kind == "i" else ("vector" if expect.ndim == 2 else "scalar")
    if expect.size == 0:
        kind = "scalar"
    p = tmp_path / "f"
    p.write_bytes(fw.header(f"{kind}Field", "f", False) + body + fw.END)
    a = read_cloud_field(p)
    assert a.dtype == expect.dtype
    np.testing.assert_array_equal(a, expect)


@pytest.mark.parametrize(
    "body",
    [
        b"\n5\n(\n1\n2\n3\n4\n)\n",  # fewer than declared
        b"\n3\n(\n1\n2\n3\n4\n)\n",  # more than declared
        b"\n3(1 2)\n",
        b"\n3\n(\n1\n2x\n3\n)\n",  # malformed number
        b"\n3\n(\n1\n2\n3\n",  # unterminated
        b"\n3{}\n",
    ],
)
def test_ascii_scalar_malformed(tmp_path, backend, body):
    p = tmp_path / "f"
    p.write_bytes(fw.header("scalarField", "f", False) + body + fw.END)
    with pytest.raises(FoamReadError):
        read_cloud_field(p)


@pytest.mark.parametrize(
    "body",
    [
        b"\n2\n(\n(1 2 3)\n(4 5)\n)\n",
        b"\n2\n(\n(1 2 3)\n(4 5 6 7)\n)\n",
        b"\n3\n(\n(1 2 3)\n4 5 6)\n(7 8 9)\n)\n",  # lost '('
        b"\n12\n(\n" + b"(1 2 3)\n" * 11 + b")\n",
        b"\n2\n(\n(1 2 3) 7\n(4 5 6)\n)\n",  # text behind a vector (a comment to pandas)
        b"\n2\n(\n(1 2 3\n(4 5 6)\n)\n",  # lost ')'
    ],
)
def test_ascii_vector_malformed(tmp_path, backend, body):
    p = tmp_path / "f"
    p.write_bytes(fw.header("vectorField", "f", False) + body + fw.END)
    with pytest.raises(FoamReadError):
        read_cloud_field(p)


def test_label_not_integer(tmp_path, backend):
    p = tmp_path / "f"
    p.write_bytes(fw.header("labelField", "f", False) + b"\n12\n(\n" + b"1\n" * 11 + b"1.5\n)\n")
    with pytest.raises(FoamReadError):
        read_cloud_field(p)


def test_binary_truncated(tmp_path):
    p = fw.cloud_field(tmp_path / "U", RNG.standard_normal((100, 3)), "vector", binary=True)
    raw = p.read_bytes()
    cut = raw.index(b"100\n(") + 5 + 1000
    p.write_bytes(raw[:cut])
    with pytest.raises(FoamReadError, match="truncated"):
        read_cloud_field(p)


def test_binary_count_mismatch(tmp_path):
    p = fw.cloud_field(tmp_path / "U", RNG.standard_normal((100, 3)), "vector", binary=True)
    p.write_bytes(p.read_bytes().replace(b"\n100\n(", b"\n99\n("))
    with pytest.raises(FoamReadError, match="not followed by"):
        read_cloud_field(p)
    p.write_bytes(p.read_bytes().replace(b"\n99\n(", b"\n101\n("))
    with pytest.raises(FoamReadError):
        read_cloud_field(p)


def test_binary_empty_list_has_no_parentheses(tmp_path):
    p = fw.cloud_field(tmp_path / "d", np.empty(0), "scalar", binary=True)
    assert b"\n0\n" in p.read_bytes() and b"0\n(" not in p.read_bytes()
    assert read_cloud_field(p).shape == (0,)


def test_trailing_garbage(tmp_path):
    p = tmp_path / "d"
    p.write_bytes(fw.header("scalarField", "d", False) + b"\n3(1 2 3)\n4(1 2 3 4)\n" + fw.END)
    with pytest.raises(FoamReadError, match="after"):
        read_cloud_field(p)


# -------------------------------------------------------------------------------- gzip


@pytest.mark.parametrize("binary", [False, True])
def test_gzip_transparent(tmp_path, backend, binary):
    v = RNG.standard_normal((500, 3))
    p = fw.cloud_field(tmp_path / "U", v, "vector", binary, gz=True)
    assert p.name == "U.gz"
    np.testing.assert_array_equal(read_cloud_field(tmp_path / "U"), v)  # finds U.gz
    np.testing.assert_array_equal(read_cloud_field(p), v)
    q = tmp_path / "plain_name"  # gzip detected from content, not from the name
    q.write_bytes(p.read_bytes())
    np.testing.assert_array_equal(read_cloud_field(q), v)


def test_gzip_truncated(tmp_path):
    p = fw.cloud_field(tmp_path / "U", RNG.standard_normal((5000, 3)), "vector", True, gz=True)
    data = gzip.decompress(p.read_bytes())
    p.write_bytes(gzip.compress(data[: len(data) // 2]))
    with pytest.raises(FoamReadError, match="truncated"):
        read_cloud_field(p)


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError):
        read_cloud_field(tmp_path / "nope")


# ---------------------------------------------------------------------------- positions


@pytest.mark.parametrize("n", [0, 1, 3, 11, 300])
@pytest.mark.parametrize("binary", [False, True])
def test_positions_roundtrip(tmp_path, backend, n, binary):
    xyz = RNG.uniform(-1, 1, (n, 3))
    cell = RNG.integers(0, 10**6, n)
    p = fw.positions(tmp_path / "positions", xyz, cell, binary)
    x, c = read_positions(p)
    assert x.shape == (n, 3) and c.shape == (n,) and c.dtype == np.int32
    np.testing.assert_array_equal(x, xyz)
    np.testing.assert_array_equal(c, cell)


@pytest.mark.parametrize("binary", [False, True])
def test_barycentric_roundtrip(tmp_path, backend, binary):
    n = 50
    bary = RNG.dirichlet(np.ones(4), n)
    cell, tf, tp = (RNG.integers(0, 1000, n) for _ in range(3))
    p = fw.coordinates(tmp_path / "coordinates", bary, cell, tf, tp, binary)
    b, c, f, t = read_barycentric(p)
    np.testing.assert_array_equal(b, bary)
    for got, want in ((c, cell), (f, tf), (t, tp)):
        assert got.dtype == np.int32
        np.testing.assert_array_equal(got, want)


def test_positions_binary_record_layout_is_31_bytes(tmp_path):
    p = fw.positions(tmp_path / "positions", np.zeros((4, 3)), np.arange(4), True)
    raw = p.read_bytes()
    start = raw.index(b"4\n(") + 3
    assert raw[start : start + 2] == b"\n(" and raw[start + 30 : start + 33] == b")\n("
    assert raw[start + 4 * 31 : start + 4 * 31 + 2] == b"\n)"


def test_positions_binary_wrong_arch(tmp_path):
    p = fw.positions(tmp_path / "positions", np.zeros((20, 3)), np.arange(20), True, label64=True)
    with pytest.raises(FoamReadError):  # 35-byte records read as 31-byte ones
        read_positions(p)


def test_positions_binary_label64_arch(tmp_path):
    p = fw.positions(tmp_path / "positions", np.ones((20, 3)), np.arange(20), True, label64=True)
    p.write_bytes(p.read_bytes().replace(b"label=32", b"label=64"))
    x, c = read_positions(p)
    np.testing.assert_array_equal(c, np.arange(20))
    assert c.dtype == np.int64


@pytest.mark.parametrize("what", ["truncate", "count+", "count-"])
def test_positions_binary_malformed(tmp_path, what):
    p = fw.positions(tmp_path / "positions", np.zeros((40, 3)), np.arange(40), True)
    raw = p.read_bytes()
    if what == "truncate":
        raw = raw[: raw.index(b"40\n(") + 4 + 31 * 20 + 7]
    else:
        raw = raw.replace(b"40\n(", b"41\n(" if what == "count+" else b"39\n(")
    p.write_bytes(raw)
    with pytest.raises(FoamReadError):
        read_positions(p)


@pytest.mark.parametrize(
    "lines",
    [
        b"(1 2 3) 4\n(1 2 3)\n",  # missing cell
        b"(1 2 3) 4\n(1 2 3) 4 5\n",  # extra label
        b"(1 2 3) 4\n(1 2 3) 4.5\n",  # non-integer cell
        b"(1 2 3) 4\n",  # fewer records than declared
        b"(1 2 3) 4 5\n(1 2 3) 4\n",  # extra label on the first line (usecols ignores it)
        b"(1 2 3 4) 5 6 7 8\n(1 2 3 4) 5 6 7 8\n",  # coordinates records, not positions
    ],
)
def test_positions_ascii_malformed(tmp_path, backend, lines):
    p = tmp_path / "positions"
    hdr = fw.header("Cloud<basicKinematicMPPICParcel>", "positions", False)
    p.write_bytes(hdr + b"2\n(\n" + lines + b")\n" + fw.END)
    with pytest.raises(FoamReadError):
        read_positions(p)


def test_positions_ascii_two_records_per_line(tmp_path, backend):
    # OpenFOAM's Istream reads tokens, so records need not be one per line; the fast path
    # refuses the layout and the careful path reads it
    p = tmp_path / "positions"
    hdr = fw.header("Cloud<basicKinematicMPPICParcel>", "positions", False)
    p.write_bytes(hdr + b"3\n(\n(1 2 3) 4 (5 6 7) 8\n(9 10 11) 12\n)\n" + fw.END)
    xyz, cell = read_positions(p)
    assert xyz.tolist() == [[1, 2, 3], [5, 6, 7], [9, 10, 11]] and cell.tolist() == [4, 8, 12]


def test_positions_wrong_file(tmp_path):
    p = fw.cloud_field(tmp_path / "U", np.zeros((3, 3)), "vector", False)
    with pytest.raises(FoamReadError, match="Cloud"):
        read_positions(p)
    q = fw.positions(tmp_path / "positions", np.zeros((3, 3)), np.arange(3), False)
    with pytest.raises(FoamReadError, match="read_positions"):
        read_cloud_field(q)


# -------------------------------------------------------------------------------- ragged


def test_ragged_ascii_field_field(tmp_path, backend):
    long = "12(" + " ".join(str(i) for i in range(12)) + ")"
    long_ml = "\n12\n(\n" + "\n".join(str(i) for i in range(12)) + "\n)\n"
    body = f"\n5\n(\n0()\n3(1 2 3)\n2{{7}}\n{long}\n{long_ml}\n)\n".encode()
    p = tmp_path / "collisionRecordsPairOrigIdOfOther"
    p.write_bytes(fw.header("labelFieldField", p.name, False) + body + fw.END)
    r = read_cloud_field(p)
    assert isinstance(r, RaggedField) and len(r) == 5
    assert r.counts.tolist() == [0, 3, 2, 12, 12]
    assert r[1].tolist() == [1, 2, 3] and r[2].tolist() == [7, 7]
    assert r[4].tolist() == list(range(12)) and r.values.dtype == np.int32


def test_ragged_ascii_vector(tmp_path, backend):
    body = b"\n3\n(\n0()\n1((1 2 3))\n2((4 5 6) (7 8 9))\n)\n"
    p = tmp_path / "collisionRecordsPairData"
    p.write_bytes(fw.header("vectorFieldField", p.name, False) + body + fw.END)
    r = read_cloud_field(p)
    assert r.values.shape == (3, 3) and r.offsets.tolist() == [0, 0, 1, 3]
    np.testing.assert_array_equal(r[2], [[4, 5, 6], [7, 8, 9]])


def test_ragged_malformed(tmp_path, backend):
    p = tmp_path / "r"
    p.write_bytes(fw.header("labelFieldField", "r", False) + b"\n2\n(\n3(1 2)\n0()\n)\n" + fw.END)
    with pytest.raises(FoamReadError):
        read_cloud_field(p)
    p.write_bytes(fw.header("labelFieldField", "r", False) + b"\n3\n(\n1(1)\n0()\n)\n" + fw.END)
    with pytest.raises(FoamReadError):
        read_cloud_field(p)


@pytest.mark.parametrize("nvalues", [0, 4])
def test_ragged_binary_compact(tmp_path, nvalues):
    offsets = np.array([0, 0, nvalues // 2, nvalues], np.int32)
    values = RNG.standard_normal((nvalues, 3))
    body = fw.binary_list(offsets, "<i4") + fw.binary_list(values, "<f8")
    p = tmp_path / "collisionRecordsWallData"
    p.write_bytes(fw.header("vectorFieldCompactField", p.name, True) + body + fw.END)
    r = read_cloud_field(p)
    assert len(r) == 3 and r.offsets.tolist() == offsets.tolist()
    np.testing.assert_array_equal(r.values, values)
    bad = fw.binary_list(np.array([0, 1, 5], np.int32), "<i4") + fw.binary_list(values, "<f8")
    p.write_bytes(fw.header("vectorFieldCompactField", p.name, True) + bad + fw.END)
    with pytest.raises(FoamReadError, match="compact"):
        read_cloud_field(p)


def test_ragged_take_and_concatenate():
    r = RaggedField(np.array([0, 2, 2, 5]), np.arange(5))
    t = r.take(np.array([2, 0, 1]))
    assert t.offsets.tolist() == [0, 3, 5, 5] and t.values.tolist() == [2, 3, 4, 0, 1]
    c = RaggedField.concatenate([r, t])
    assert len(c) == 6 and c[5].tolist() == [] and c[3].tolist() == [2, 3, 4]


# ------------------------------------------------------------------------------ read_cloud


def _cloud(tmp_path, n=20, bad=None):
    d = tmp_path / "0.1" / "lagrangian" / "kinematicCloud"
    d.mkdir(parents=True)
    xyz = RNG.uniform(size=(n, 3))
    fw.positions(d / "positions", xyz, np.arange(n), binary=True)
    fw.coordinates(
        d / "coordinates",
        RNG.dirichlet(np.ones(4), n),
        np.arange(n),
        *[np.zeros(n, int)] * 2,
        binary=False,
    )
    fw.cloud_field(d / "d", np.full(n, 1e-3), "scalar", binary=False)
    fw.cloud_field(d / "U", RNG.standard_normal((n, 3)), "vector", binary=False, gz=True)
    fw.cloud_field(d / "origId", np.arange(bad or n), "label", binary=True)
    rag = fw.header("labelFieldField", "collisionRecordsPairAccessed", False)
    (d / "collisionRecordsPairAccessed").write_bytes(rag + f"\n{n}{{0()}}\n".encode())
    return tmp_path / "0.1", xyz


def test_read_cloud(tmp_path):
    tdir, xyz = _cloud(tmp_path)
    c = read_cloud(tdir)
    assert list(c) == ["positions", "cell", "U", "d", "origId"]  # ragged skipped by default
    np.testing.assert_array_equal(c["positions"], xyz)
    c2 = read_cloud(tdir, fields=["coordinates", "d"])
    assert set(c2) == {"coordinates", "cell", "tetFace", "tetPt", "d"}
    with pytest.raises(FileNotFoundError, match="available"):
        read_cloud(tdir, fields=["nope"])
    with pytest.raises(FileNotFoundError, match="cloud"):
        read_cloud(tdir, cloud="sand")


def test_read_cloud_count_mismatch(tmp_path):
    tdir, _ = _cloud(tmp_path, bad=19)
    with pytest.raises(FoamReadError, match="parcel counts"):
        read_cloud(tdir)


# ---------------------------------------------------------------------------------- fields


@pytest.mark.parametrize("binary", [False, True])
@pytest.mark.parametrize("n", [1, 7, 40])
def test_internal_field(tmp_path, backend, binary, n):
    v = RNG.standard_normal((n, 3))
    p = fw.vol_field(tmp_path / "U.air", "volVectorField", v, binary)
    np.testing.assert_array_equal(read_internal_field(p), v)
    np.testing.assert_array_equal(read_internal_field(p, n_cells=n), v)
    with pytest.raises(FoamReadError, match="n_cells"):
        read_internal_field(p, n_cells=n + 1)
    s = RNG.standard_normal(n)
    q = fw.vol_field(tmp_path / "UCoeff", "volScalarField::Internal", s, binary, key="value")
    np.testing.assert_array_equal(read_internal_field(q), s)


def test_internal_field_uniform(tmp_path):
    p = fw.vol_field(tmp_path / "p", "volScalarField", ("uniform", 1.5), False)
    a = read_internal_field(p)
    assert a.shape == () and a == 1.5
    np.testing.assert_array_equal(read_internal_field(p, n_cells=4), np.full(4, 1.5))
    q = fw.vol_field(tmp_path / "U", "volVectorField", ("uniform", [0.0, 0, -1]), False, gz=True)
    np.testing.assert_array_equal(read_internal_field(q), [0, 0, -1])
    assert read_internal_field(q, n_cells=3).shape == (3, 3)


def test_internal_field_wrong(tmp_path):
    p = fw.cloud_field(tmp_path / "U", np.zeros((3, 3)), "vector", False)
    with pytest.raises(FoamReadError, match="not a vol"):
        read_internal_field(p)
    q = tmp_path / "T"
    q.write_bytes(
        fw.header("volScalarField", "T", False)
        + b"dimensions [0 0 0 1 0 0 0];\ninternalField nonuniform List<vector> 1((1 2 3));\n"
    )
    with pytest.raises(FoamReadError, match="List<vector>"):
        read_internal_field(q)


def test_gzip_corrupt(tmp_path):
    p = fw.cloud_field(tmp_path / "U", RNG.standard_normal((5000, 3)), "vector", False, gz=True)
    raw = p.read_bytes()
    p.write_bytes(raw[: len(raw) // 2])
    with pytest.raises(FoamReadError, match="compressed"):
        read_cloud_field(p)


def test_positions_contiguous(tmp_path):
    xyz = RNG.uniform(size=(30, 3))
    p = fw.positions(tmp_path / "positions", xyz, np.arange(30), True)
    x, c = read_positions(p)
    assert not x.flags.c_contiguous  # a view into the 31-byte records
    xc, cc = read_positions(p, contiguous=True)
    assert xc.flags.c_contiguous and cc.flags.c_contiguous
    np.testing.assert_array_equal(xc, xyz)
    np.testing.assert_array_equal(cc, np.arange(30))


def test_read_cloud_without_positions(tmp_path):
    tdir, _ = _cloud(tmp_path)
    (tdir / "lagrangian" / "kinematicCloud" / "positions").unlink()
    c = read_cloud(tdir)
    assert {"coordinates", "cell", "tetFace", "tetPt"} <= set(c) and "positions" not in c


def test_positions_ascii_label_beyond_int32(tmp_path, backend):
    # an ASCII file from a label=64 build carries no arch: labels above 2^31 widen to int64
    p = tmp_path / "positions"
    hdr = fw.header("Cloud<basicKinematicMPPICParcel>", "positions", False)
    p.write_bytes(hdr + b"2\n(\n(1 2 3) 4\n(5 6 7) 3000000000\n)\n" + fw.END)
    _, cell = read_positions(p)
    assert cell.dtype == np.int64 and cell.tolist() == [4, 3_000_000_000]
    p.write_bytes(hdr + b"2\n(\n(1 2 3) 4\n(5 6 7) 8\n)\n" + fw.END)
    assert read_positions(p)[1].dtype == np.int32


def test_labels_beyond_2_53_are_exact(tmp_path, backend):
    # label=64 data in ASCII: float64 (the numpy path's first parse) would round these
    big = [2**53 + 1, 999999999999999999, -(2**60) - 3] * 5
    p = tmp_path / "origId"
    hdr = fw.header("labelField", "origId", False, arch="LSB;label=64;scalar=64")
    p.write_bytes(hdr + b"\n15\n(\n" + b"\n".join(b"%d" % v for v in big) + b"\n)\n" + fw.END)
    assert read_cloud_field(p).tolist() == big
    # and as the labels of Cloud records
    lines = b"".join(b"(0.5 0.25 0.125) %d\n" % v for v in big)
    hdr = fw.header("Cloud<basicKinematicMPPICParcel>", "positions", False)
    q = tmp_path / "positions"
    q.write_bytes(hdr + b"15\n(\n" + lines + b")\n" + fw.END)
    assert read_positions(q)[1].tolist() == big
