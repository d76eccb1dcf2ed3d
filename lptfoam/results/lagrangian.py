"""Lagrangian cloud files written by OpenFOAM (MPPICFoam, DPMFoam, denseParticleFoam, ...).

A time directory ``<t>/lagrangian/<cloud>/`` holds one file per parcel property:

* ``scalarField`` / ``vectorField`` / ``labelField`` (``d``, ``U``, ``origId`` ...) ->
  :func:`read_cloud_field` gives ``(N,)`` / ``(N, 3)`` float64 or ``(N,)`` int32;
* ``positions`` (``Cloud<...>``, Cartesian ``(x y z) celli``) -> :func:`read_positions`;
* ``coordinates`` (barycentric ``(a b c d) celli tetFacei tetPti``) -> :func:`read_barycentric`;
* Foundation (9 on) writes only those barycentric records, into a file named ``positions``
  (``IOPosition.C@version-12``): :func:`read_cloud_places` tells the two kinds of ``positions``
  apart by their records, and :func:`read_cloud` turns barycentric ones into x, y, z with the
  mesh (:mod:`lptfoam.foam.barycentric`; serial cases);
* DPMFoam collision records ``collisionRecords*`` (``labelFieldField``/``vectorFieldField`` in
  ASCII, ``...CompactField`` in binary) -> :class:`RaggedField` (offsets + flat values).

:func:`read_cloud` reads a whole cloud into a dict; for a decomposed case it concatenates the
``processor<N>`` pieces (:func:`read_cloud_decomposed`).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lptfoam.foam.asciilist import ParseFailed, _np_numbers
from lptfoam.foam.barycentric import TetDecomposition
from lptfoam.foam.casedir import CaseDir
from lptfoam.foam.lists import NCOMP, FoamFileReader, to_label
from lptfoam.foam.records import CloudReader
from lptfoam.foam.stream import FoamReadError, read_header

__all__ = [
    "RaggedField",
    "read_cloud_field",
    "read_positions",
    "read_barycentric",
    "read_cloud_places",
    "list_clouds",
    "list_cloud_fields",
    "read_cloud",
    "read_cloud_decomposed",
    "read_cloud_properties",
    "CLOUD_FILES",
]

#: files of a cloud directory that are not per-parcel property fields
CLOUD_FILES = ("positions", "coordinates")

_TYPES = "label|scalar|vector|sphericalTensor|symmTensor|tensor"
_FLAT_RE = re.compile(rf"^({_TYPES})(?:Field|List)$")
_NESTED_RE = re.compile(rf"^({_TYPES})(?:Field|List)(Compact)?(?:Field|List)$")
_INNER_RE = re.compile(
    rb"\s*(\d+)\s*(?:\(((?:[^()]|\([^()]*\))*)\)|\{([^{}]*)\})",
)


@dataclass(frozen=True)
class RaggedField:
    """A variable-length list per parcel: parcel ``i`` owns ``values[offsets[i]:offsets[i+1]]``.

    (DPMFoam's ``collisionRecords*`` files.)
    """

    offsets: np.ndarray  #: (N+1,) int64, offsets[0] == 0
    values: np.ndarray  #: (M,) or (M, ncomp)

    def __len__(self) -> int:
        return len(self.offsets) - 1

    def __getitem__(self, i: int) -> np.ndarray:
        return self.values[self.offsets[i] : self.offsets[i + 1]]

    @property
    def counts(self) -> np.ndarray:
        return np.diff(self.offsets)

    @staticmethod
    def concatenate(parts: Sequence[RaggedField]) -> RaggedField:
        if not parts:
            raise ValueError("nothing to concatenate")
        offs = [np.zeros(1, np.int64)]
        base = 0
        for p in parts:
            offs.append(p.offsets[1:] + base)
            base += p.offsets[-1]
        return RaggedField(np.concatenate(offs), np.concatenate([p.values for p in parts]))

    def take(self, order: np.ndarray) -> RaggedField:
        """Reordered copy (parcel ``k`` of the result is parcel ``order[k]``)."""
        counts = self.counts[order]
        offs = np.zeros(len(order) + 1, np.int64)
        np.cumsum(counts, out=offs[1:])
        idx = np.repeat(self.offsets[:-1][order] - offs[:-1], counts) + np.arange(offs[-1])
        return RaggedField(offs, self.values[idx])


def _classify(cls: str) -> tuple[str, str]:
    """class name -> (element type, "flat" | "nested" | "compact" | "cloud")."""
    if cls.startswith("Cloud<"):
        return "", "cloud"
    m = _FLAT_RE.match(cls)
    if m:
        return m.group(1), "flat"
    m = _NESTED_RE.match(cls)
    if m:
        return m.group(1), "compact" if m.group(2) else "nested"
    raise ValueError(cls)


# --------------------------------------------------------------------------------------------
# single files
# --------------------------------------------------------------------------------------------


def read_cloud_field(path: str | Path) -> np.ndarray | RaggedField:
    """One lagrangian property file (``path`` or ``path.gz``).

    scalar -> float64 ``(N,)``; vector -> ``(N, 3)``; tensor types -> ``(N, ncomp)``;
    label -> int32 ``(N,)``.  ASCII compact ``N{value}`` is expanded.  ``...FieldField`` and
    ``...CompactField`` (collision records) give a :class:`RaggedField`.
    """
    with FoamFileReader(path) as r:
        cls = r.header.class_name
        try:
            base, kind = _classify(cls)
        except ValueError:
            raise r.error(f"unsupported lagrangian field class {cls!r}") from None
        if kind == "cloud":
            raise r.error(
                f"{cls} file ({r.header.object_name}): use read_positions / read_barycentric"
            )
        ncomp = NCOMP[base]
        dtype = r.label_dtype if base == "label" else r.scalar_dtype
        if kind == "flat":
            out = r.read_flat_list(ncomp, dtype, what=r.header.object_name or "field", last=True)
        elif kind == "compact":
            offsets = r.read_flat_list(1, r.label_dtype, what="offsets").astype(np.int64)
            values = r.read_flat_list(ncomp, dtype, what="values", last=True)
            if len(offsets) == 0:
                offsets = np.zeros(1, np.int64)
            if (
                offsets[0] != 0
                or offsets[-1] != len(values)
                or (len(offsets) > 1 and np.any(np.diff(offsets) < 0))
            ):
                raise r.error(
                    f"inconsistent compact list: offsets {offsets[0]}..{offsets[-1]} for "
                    f"{len(values)} values"
                )
            out = RaggedField(offsets, values)
        else:
            out = _read_nested(r, ncomp, dtype)
        r.expect_end()
        return out


def _read_nested(r: FoamFileReader, ncomp: int, dtype: np.dtype) -> RaggedField:
    """ASCII ``N( n(...) n{v} ... )`` list of lists."""
    if r.binary:
        raise r.error("binary non-compact list of lists is not supported")
    n, kind = r.read_list_prefix()
    if kind != "(":
        raise r.error("expected '(' opening a list of lists")
    body = r._balanced_rest()
    is_label = np.dtype(dtype).kind in "iu"
    pdt = np.int64 if is_label else np.float64
    counts = []
    chunks = []
    pos = 0
    end = len(body)
    m_ = _INNER_RE.match
    while True:
        m = m_(body, pos)
        if m is None:
            if body[pos:].strip():
                raise r.error(f"malformed list of lists near {body[pos : pos + 30]!r}")
            break
        pos = m.end()
        k = int(m.group(1))
        counts.append(k)
        inner = m.group(2)
        try:
            if inner is not None:
                v = _np_numbers(inner, pdt) if k else np.empty(0, pdt)
                if v.size != k * ncomp:
                    raise r.error(f"inner list declares {k} elements, has {v.size / ncomp:g}")
            else:
                one = _np_numbers(m.group(3), pdt)
                if one.size != ncomp:
                    raise r.error(f"bad uniform inner value {m.group(3)!r}")
                v = np.tile(one, k)
        except ParseFailed as e:
            raise r.error(f"malformed number in list of lists: {e}") from None
        chunks.append(v)
        if pos >= end:
            break
    if n is not None and len(counts) != n:
        raise r.error(f"list of lists declares {n} entries, found {len(counts)}")
    offsets = np.zeros(len(counts) + 1, np.int64)
    np.cumsum(np.asarray(counts, np.int64), out=offsets[1:])
    values = np.concatenate(chunks) if chunks else np.empty(0, pdt)
    if is_label:
        values = to_label(values, r.label_dtype)
    if ncomp > 1:
        values = values.reshape(-1, ncomp)
    return RaggedField(offsets, values)


def _read_cloud_records(path, object_name: str, nscalar: int, nlabel: int):
    with CloudReader(path) as r:
        cls = r.header.class_name
        if not cls.startswith("Cloud<"):
            raise r.error(f"class {cls!r} is not a Cloud position file")
        obj = r.header.object_name
        if obj and obj != object_name:
            raise r.error(f"object is {obj!r}, expected {object_name!r}")
        n, kind = r.read_list_prefix()
        if kind == "empty":
            s = np.empty((0, nscalar))
            lab = np.empty((0, nlabel), r.label_dtype.newbyteorder("="))
        elif kind != "(":
            raise r.error(f"expected '(' after the parcel count {n}")
        elif r.binary:
            s, lab = r.read_binary_records(n, nscalar, nlabel)
        else:
            s, lab = r.read_ascii_records(n, nscalar, nlabel)
        r.expect_end()
        return s, lab


def read_positions(path: str | Path, contiguous: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """``positions`` file -> ``(xyz (N, 3) float64, cell (N,) int32)``.

    Binary files give strided views into the record buffer (fast, 1.1x the memory of the
    arrays); ``contiguous=True`` returns C-contiguous copies instead.
    """
    s, lab = _read_cloud_records(path, "positions", 3, 1)
    out = s, lab[:, 0]
    return tuple(np.ascontiguousarray(a) for a in out) if contiguous else out


def read_barycentric(
    path: str | Path, contiguous: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``coordinates`` file -> ``(coords (N, 4), cell (N,), tetFace (N,), tetPt (N,))``.

    Views for binary files, as in :func:`read_positions`.
    """
    s, lab = _read_cloud_records(path, "coordinates", 4, 3)
    out = s, lab[:, 0], lab[:, 1], lab[:, 2]
    return tuple(np.ascontiguousarray(a) for a in out) if contiguous else out


def read_cloud_places(path: str | Path) -> tuple[str, tuple[np.ndarray, ...]]:
    """A ``positions`` file of either fork, told apart by the shape of its records.

    ESI's Cartesian ``(x y z) celli`` -> ``("cartesian", (xyz, cell))``; Foundation's
    barycentric ``(a b c d) celli tetFacei tetPti`` (the records of ESI's ``coordinates``) ->
    ``("barycentric", (coords, cell, tetFace, tetPt))``. A record of neither shape fails on the
    Cartesian reading, whose error is raised. An empty list reads as Cartesian.
    """
    try:
        s, lab = _read_cloud_records(path, "positions", 3, 1)
        return "cartesian", (s, lab[:, 0])
    except FoamReadError as cartesian:
        try:
            s, lab = _read_cloud_records(path, "positions", 4, 3)
        except FoamReadError:
            raise cartesian from None
        return "barycentric", (s, lab[:, 0], lab[:, 1], lab[:, 2])


def case_tets(case: str | Path) -> TetDecomposition:
    """The tet decomposition of a serial case's static mesh (for barycentric records)."""
    from lptfoam.foam.polymesh import read_mesh

    m = read_mesh(case)
    return TetDecomposition(
        m.points, m.face_offsets, m.face_points, m.owner, m.neighbour, m.cell_centres
    )


# --------------------------------------------------------------------------------------------
# directories
# --------------------------------------------------------------------------------------------


def _strip_gz(name: str) -> str:
    return name[:-3] if name.endswith(".gz") else name


def list_clouds(time_dir: str | Path) -> list[str]:
    """Cloud names under ``<time_dir>/lagrangian`` (sorted; [] if there is none)."""
    lag = Path(time_dir) / "lagrangian"
    if not lag.is_dir():
        return []
    return sorted(p.name for p in lag.iterdir() if p.is_dir())


def list_cloud_fields(cloud_dir: str | Path) -> list[str]:
    """Entry names (``.gz`` stripped) in a cloud directory, sorted: its files (and anything
    else there, which its reader then refuses by name)."""
    return sorted({_strip_gz(p.name) for p in Path(cloud_dir).iterdir()})


def _is_ragged(path: Path) -> bool:
    try:
        _, kind = _classify(read_header(path).class_name)
    except ValueError:
        return False
    return kind in ("nested", "compact")


#: the mesh's tet decomposition, made when a cloud's positions are barycentric (None: none)
Tets = Callable[[], TetDecomposition] | None


def _no_tets() -> TetDecomposition:
    raise FoamReadError(
        "processor*", "barycentric positions (Foundation layout) of a decomposed case: the "
        "processor boundaries' tets are not known here; run reconstructPar first",
    )  # fmt: skip


def _read_cloud_dir(
    cdir: Path, fields: Iterable[str] | None, tets: Tets = None
) -> dict[str, object]:
    available = list_cloud_fields(cdir)
    if fields is None:
        want = [f for f in available if f not in CLOUD_FILES and not _is_ragged(cdir / f)]
        with_pos = "positions" in available
        with_bary = not with_pos and "coordinates" in available  # e.g. mapFields output
    else:
        fields = list(fields)
        want = [f for f in fields if f not in (*CLOUD_FILES, "cell", "tetFace", "tetPt")]
        with_pos = "positions" in fields or ("cell" in fields and "coordinates" not in fields)
        with_bary = "coordinates" in fields or "tetFace" in fields or "tetPt" in fields
        missing = [f for f in want if f not in available]
        if with_pos and "positions" not in available:
            missing.append("positions")
        if with_bary and "coordinates" not in available and "positions" not in available:
            missing.append("coordinates")
        if missing:
            raise FileNotFoundError(
                f"{cdir}: no {', '.join(missing)} (available: {', '.join(available)})"
            )
    out: dict[str, object] = {}
    if (with_pos or with_bary) and "coordinates" not in available and "positions" in available:
        kind, places = read_cloud_places(cdir / "positions")
        if kind == "cartesian" and with_bary:
            raise FileNotFoundError(f"{cdir}: no coordinates (available: {', '.join(available)})")
        if kind == "barycentric":  # Foundation: the positions file holds barycentric records
            c, cell, tf, tp = places
            if with_pos:
                mesh = tets() if tets is not None else case_tets(cdir.parents[2])
                out["positions"] = mesh.positions(c, cell, tf, tp)
            out["cell"] = cell
            if with_bary:
                out["coordinates"], out["tetFace"], out["tetPt"] = c, tf, tp
            with_pos = with_bary = False
        else:
            out["positions"], out["cell"] = places
            with_pos = False
    if with_pos:
        out["positions"], out["cell"] = read_positions(cdir / "positions")
    if with_bary:
        c, cell, tf, tp = read_barycentric(cdir / "coordinates")
        out["coordinates"] = c
        if "cell" not in out:
            out["cell"] = cell
        elif not np.array_equal(out["cell"], cell):
            raise FoamReadError(cdir, "positions and coordinates disagree on the cells")
        out["tetFace"], out["tetPt"] = tf, tp
    for f in want:
        out[f] = read_cloud_field(cdir / f)
    sizes = {k: len(v) for k, v in out.items()}
    if len(set(sizes.values())) > 1:
        # name the file that disagrees with the positions (or with the most files)
        counts = list(sizes.values())
        ref = sizes.get("positions", max(set(counts), key=counts.count))
        odd = next(k for k, n in sizes.items() if n != ref)
        raise FoamReadError(cdir / odd, f"fields have different parcel counts: {sizes}")
    return out


def read_cloud(
    time_dir: str | Path,
    cloud: str = "kinematicCloud",
    fields: Iterable[str] | None = None,
    decomposed: bool | None = None,
    tets: Tets = None,
) -> dict[str, object]:
    """Read a cloud of one time directory into ``{name: array}``.

    * ``fields=None``: every per-parcel field file plus ``"positions"`` (N, 3) and ``"cell"`` (N,)
      when a ``positions`` file exists (else the barycentric ones below); ragged collision-record
      files are skipped (name them in ``fields`` to get :class:`RaggedField` values).
      ``"coordinates"`` in ``fields`` adds the barycentric ``"coordinates"`` (N, 4),
      ``"tetFace"``, ``"tetPt"``.
    * All arrays have the same length N (checked).
    * Decomposed cases: if ``time_dir`` (``<case>/<time>``) has no ``lagrangian/<cloud>`` but
      ``<case>/processor*/<time>`` exist, the processor pieces are concatenated in processor
      order (``decomposed=None``, the default); ``decomposed=True`` forces that, ``False``
      forbids it.
    * Foundation's barycentric ``positions`` become x, y, z through the case's mesh (``tets``
      gives its decomposition, made once by a caller reading many times; default: read here).
    """
    tdir = Path(time_dir)
    cdir = tdir / "lagrangian" / cloud
    if decomposed is None:
        decomposed = not cdir.is_dir() and bool(CaseDir(tdir.parent).processor_dirs())
    if decomposed:
        return read_cloud_decomposed(tdir.parent, tdir.name, cloud, fields)
    if not cdir.is_dir():
        clouds = list_clouds(tdir)
        raise FileNotFoundError(f"no cloud {cloud!r} in {tdir} (clouds there: {clouds or 'none'})")
    return _read_cloud_dir(cdir, fields, tets)


def read_cloud_decomposed(
    case_dir: str | Path,
    time_name: str,
    cloud: str = "kinematicCloud",
    fields: Iterable[str] | None = None,
) -> dict[str, object]:
    """Concatenate ``processor<N>/<time_name>/lagrangian/<cloud>`` over all processors.

    Processors without a cloud directory at that time (no parcels) contribute nothing; a
    processor missing the time directory itself is an error.
    """
    case = Path(case_dir)
    procs = CaseDir(case).processor_dirs()
    if not procs:
        raise FileNotFoundError(f"{case}: no processor* directories")
    pieces = []
    names = None
    for p in procs:
        if not (p / time_name).is_dir():
            raise FileNotFoundError(f"{p}: no time directory {time_name!r}")
        cdir = p / time_name / "lagrangian" / cloud
        if not cdir.is_dir():
            continue
        d = _read_cloud_dir(cdir, fields, _no_tets)
        if names is None:
            names = list(d)
            fields = names  # the same files from every processor
        elif list(d) != names:
            raise FoamReadError(cdir, f"fields {list(d)} differ from processor0's {names}")
        pieces.append(d)
    if not pieces:
        raise FileNotFoundError(f"no cloud {cloud!r} at time {time_name} in any processor")
    out: dict[str, object] = {}
    for k in names:
        vals = [d[k] for d in pieces]
        if isinstance(vals[0], RaggedField):
            out[k] = RaggedField.concatenate(vals)
        else:
            out[k] = np.concatenate(vals)
    return out


def read_cloud_properties(time_dir: str | Path, cloud: str = "kinematicCloud") -> dict[str, int]:
    """``particleCount`` per processor from ``<t>/uniform/lagrangian/<cloud>/cloudProperties``.

    Note: OpenFOAM's ``particleCount`` is the per-processor particle *id counter* (parcels ever
    created there), which equals the current parcel count only while no parcel has left the
    domain.  Returns e.g. ``{"processor0": 2873}``.  For a decomposed case (``<case>/<t>``
    without ``uniform/``) the copy in ``processor0/<t>`` is read; it lists every processor.
    """
    tdir = Path(time_dir)
    rel = Path("uniform") / "lagrangian" / cloud / "cloudProperties"
    p = tdir / rel
    if not (p.exists() or p.with_name(p.name + ".gz").exists()):
        procs = CaseDir(tdir.parent).processor_dirs()
        if procs:  # decomposed case: every processor's copy lists all processors
            p = procs[0] / tdir.name / rel
    with FoamFileReader(p) as r:
        text = r.read_rest()
    found = re.findall(rb"(processor\d+)\s*\{\s*particleCount\s+(\d+)\s*;", text)
    if not found:
        raise FoamReadError(p, "no processorN { particleCount N; } entries")
    return {k.decode(): int(v) for k, v in found}
