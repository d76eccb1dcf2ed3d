"""One file of a Lagrangian cloud directory written by OpenFOAM v1912 (MPPICFoam, DPMFoam, ...).

* ``scalarField`` / ``vectorField`` / ``labelField`` (``d``, ``U``, ``origId`` ...) ->
  :func:`read_cloud_field` gives ``(N,)`` / ``(N, 3)`` float64 or ``(N,)`` int32;
* ``positions`` (``Cloud<...>``, Cartesian ``(x y z) celli``) -> :func:`read_positions`;
* ``coordinates`` (barycentric ``(a b c d) celli tetFacei tetPti``) -> :func:`read_barycentric`;
* DPMFoam collision records ``collisionRecords*`` (``labelFieldField``/``vectorFieldField`` in
  ASCII, ``...CompactField`` in binary) -> :class:`RaggedField` (offsets + flat values).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lptfoam.foam.asciilist import ParseFailed, _np_numbers
from lptfoam.foam.lists import NCOMP, FoamFileReader, to_label
from lptfoam.foam.records import CloudReader
from lptfoam.foam.stream import FoamReadError

__all__ = [
    "RaggedField",
    "read_barycentric",
    "read_cloud_field",
    "read_cloud_places",
    "read_positions",
]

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
        out: np.ndarray | RaggedField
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
    pdt = np.dtype(np.int64) if is_label else np.dtype(np.float64)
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
            assert n is not None  # read_list_prefix refuses a binary list without its size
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
    xyz, cell = s, lab[:, 0]
    if contiguous:
        return np.ascontiguousarray(xyz), np.ascontiguousarray(cell)
    return xyz, cell


def read_barycentric(
    path: str | Path, contiguous: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``coordinates`` file -> ``(coords (N, 4), cell (N,), tetFace (N,), tetPt (N,))``.

    Views for binary files, as in :func:`read_positions`.
    """
    s, lab = _read_cloud_records(path, "coordinates", 4, 3)
    out = s, lab[:, 0], lab[:, 1], lab[:, 2]
    if contiguous:
        c, cell, tet_face, tet_pt = (np.ascontiguousarray(a) for a in out)
        return c, cell, tet_face, tet_pt
    return out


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
