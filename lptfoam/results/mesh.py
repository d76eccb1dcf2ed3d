"""``constant/polyMesh`` reader and OpenFOAM's cell-centre / cell-volume algorithm in numpy.

Faces are kept in compact form (``face_offsets`` (F+1,), ``face_points`` flat), as OpenFOAM
writes them in binary (``faceCompactList``: an offsets list followed by the flat labels).  ASCII
``faceList`` (``4(a b c d)`` per face) is converted to the same form.

Geometry follows ``primitiveMesh::makeFaceCentresAndAreas`` and
``primitiveMesh::makeCellCentresAndVols`` (v1912) operation by operation: triangles directly;
other faces split into triangles around the point average and area-weighted; cells split into
face pyramids around the average of their face centres.  The accumulations run in OpenFOAM's
order (owner faces, then neighbour faces, each by face index), so results agree with
``postProcess -func writeCellCentres`` / ``writeCellVolumes`` to round-off.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from .foamfile import (
    FoamFileReader,
    FoamReadError,
    _np_numbers,
    _ParseFailed,
    _to_label,
    resolve_path,
)

__all__ = [
    "Mesh",
    "read_mesh",
    "read_cell_zones",
    "face_centres_and_areas",
    "cell_centres_and_volumes",
]

VSMALL = 1.0e-300
ROOTVSMALL = 1.0e-150


@dataclass
class Mesh:
    """A polyMesh: points, compact faces, owner/neighbour; geometry computed on first use."""

    points: np.ndarray  #: (P, 3) float64
    face_offsets: np.ndarray  #: (F+1,) int64
    face_points: np.ndarray  #: (sum of face sizes,) int32/int64
    owner: np.ndarray  #: (F,)
    neighbour: np.ndarray  #: (F_internal,)
    n_cells: int
    path: Path | None = None
    _cache: dict = field(default_factory=dict, repr=False)

    @property
    def n_points(self) -> int:
        return len(self.points)

    @property
    def n_faces(self) -> int:
        return len(self.face_offsets) - 1

    @property
    def n_internal_faces(self) -> int:
        return len(self.neighbour)

    def face(self, i: int) -> np.ndarray:
        return self.face_points[self.face_offsets[i] : self.face_offsets[i + 1]]

    @cached_property
    def _face_geometry(self) -> tuple[np.ndarray, np.ndarray]:
        return face_centres_and_areas(self.points, self.face_offsets, self.face_points)

    @property
    def face_centres(self) -> np.ndarray:
        return self._face_geometry[0]

    @property
    def face_areas(self) -> np.ndarray:
        """Face area vectors (normal * area), pointing out of the owner cell."""
        return self._face_geometry[1]

    @cached_property
    def _cell_geometry(self) -> tuple[np.ndarray, np.ndarray]:
        fc, fa = self._face_geometry
        return cell_centres_and_volumes(fc, fa, self.owner, self.neighbour, self.n_cells)

    @property
    def cell_centres(self) -> np.ndarray:
        """(n_cells, 3) float64."""
        return self._cell_geometry[0]

    @property
    def cell_volumes(self) -> np.ndarray:
        """(n_cells,) float64."""
        return self._cell_geometry[1]


# --------------------------------------------------------------------------------------------
# geometry
# --------------------------------------------------------------------------------------------


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]


def _segment_sum(x: np.ndarray, starts: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """Per-segment sums accumulated strictly left to right, as OpenFOAM's loops do.

    (``np.add.reduceat`` associates differently and would differ in the last bit.)  Segments
    are grouped by length; each group is summed with one vectorised add per position.
    """
    out = np.empty((len(starts), *x.shape[1:]), x.dtype)
    if len(starts) == 0:
        return out
    uniq = np.unique(sizes)
    for k in uniq:
        sel = slice(None) if len(uniq) == 1 else np.flatnonzero(sizes == k)
        base = starts[sel]
        acc = x[base]
        for j in range(1, int(k)):
            acc += x[base + j]
        out[sel] = acc
    return out


def face_centres_and_areas(
    points: np.ndarray, offsets: np.ndarray, labels: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Face centres (F, 3) and area vectors (F, 3) as in primitiveMesh (v1912)."""
    points = np.asarray(points, np.float64)
    nf = len(offsets) - 1
    sizes = np.diff(offsets)
    if nf and sizes.min() < 3:
        raise ValueError("faces with fewer than 3 points")
    fctr = np.empty((nf, 3))
    farea = np.empty((nf, 3))
    tri = sizes == 3
    if tri.any():
        s = offsets[:-1][tri]
        p0 = points[labels[s]]
        p1 = points[labels[s + 1]]
        p2 = points[labels[s + 2]]
        fctr[tri] = (1.0 / 3.0) * (p0 + p1 + p2)
        farea[tri] = 0.5 * _cross(p1 - p0, p2 - p0)
    poly = ~tri
    if poly.any():
        if tri.any():
            # compact sub-list of the non-triangle faces
            psz = sizes[poly]
            poffs = np.zeros(len(psz) + 1, np.int64)
            np.cumsum(psz, out=poffs[1:])
            idx = np.repeat(offsets[:-1][poly] - poffs[:-1], psz) + np.arange(poffs[-1])
            plabels = labels[idx]
        else:
            psz, poffs, plabels = sizes, np.asarray(offsets, np.int64), labels
        starts = poffs[:-1]
        p = points[plabels]  # (L, 3)
        nxt = np.arange(1, len(plabels) + 1)
        nxt[poffs[1:] - 1] = starts  # wrap to the face's first point
        pn = p[nxt]
        fcentre = _segment_sum(p, starts, psz) / psz[:, None]
        fce = np.repeat(fcentre, psz, axis=0)
        c = p + pn + fce
        n = _cross(pn - p, fce - p)
        a = np.sqrt(_dot(n, n))
        sum_n = _segment_sum(n, starts, psz)
        sum_a = _segment_sum(a, starts, psz)
        sum_ac = _segment_sum(a[:, None] * c, starts, psz)
        small = sum_a < ROOTVSMALL
        with np.errstate(invalid="ignore", divide="ignore"):
            ctr = (1.0 / 3.0) * sum_ac / sum_a[:, None]
        area = 0.5 * sum_n
        ctr[small] = fcentre[small]
        area[small] = 0.0
        fctr[poly] = ctr
        farea[poly] = area
    return fctr, farea


def cell_centres_and_volumes(
    fctr: np.ndarray,
    farea: np.ndarray,
    owner: np.ndarray,
    neighbour: np.ndarray,
    n_cells: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Cell centres (C, 3) and volumes (C,) by face-pyramid decomposition (primitiveMesh)."""
    nint = len(neighbour)
    cells = np.concatenate([owner, neighbour]).astype(np.intp)
    fidx = np.concatenate([np.arange(len(owner)), np.arange(nint)])

    def acc(w: np.ndarray) -> np.ndarray:
        # sequential in the order of `cells`: OpenFOAM's owner loop, then neighbour loop
        return np.bincount(cells, weights=w, minlength=n_cells)

    nfaces = np.bincount(cells, minlength=n_cells)
    if len(nfaces) > n_cells:
        raise ValueError("owner/neighbour reference cells beyond n_cells")
    fc_all = fctr[fidx]
    cest = np.empty((n_cells, 3))
    with np.errstate(invalid="ignore", divide="ignore"):
        for k in range(3):
            cest[:, k] = acc(fc_all[:, k]) / nfaces
    ce = cest[cells]
    # 3*pyramid volume: owner side fA.(fc - cEst), neighbour side fA.(cEst - fc)
    d = np.concatenate([fctr[: len(owner)] - ce[: len(owner)], ce[len(owner) :] - fctr[:nint]])
    pyr3 = _dot(farea[fidx], d)
    pc = (3.0 / 4.0) * fc_all + (1.0 / 4.0) * ce
    vol = acc(pyr3)
    ctr = np.empty((n_cells, 3))
    for k in range(3):
        ctr[:, k] = acc(pyr3 * pc[:, k])
    ok = np.abs(vol) > VSMALL
    with np.errstate(invalid="ignore", divide="ignore"):
        ctr = np.where(ok[:, None], ctr / vol[:, None], cest)
    vol *= 1.0 / 3.0
    return ctr, vol


# --------------------------------------------------------------------------------------------
# files
# --------------------------------------------------------------------------------------------


def _read_labels(path: Path, what: str) -> tuple[np.ndarray, dict[str, str]]:
    with FoamFileReader(path) as r:
        a = r.read_flat_list(1, r.label_dtype, what=what, last=True)
        r.expect_end()
        return a, r.header.entries


def _read_points(path: Path) -> np.ndarray:
    with FoamFileReader(path) as r:
        a = r.read_flat_list(3, r.scalar_dtype, what="points", last=True)
        r.expect_end()
        return a.astype(np.float64, copy=False)


def _read_faces(path: Path) -> tuple[np.ndarray, np.ndarray]:
    with FoamFileReader(path) as r:
        cls = r.header.class_name
        if cls == "faceCompactList":
            offs = r.read_flat_list(1, r.label_dtype, what="face offsets").astype(np.int64)
            labels = r.read_flat_list(1, r.label_dtype, what="face labels", last=True)
            r.expect_end()
            if len(offs) == 0:
                offs = np.zeros(1, np.int64)
            if offs[0] != 0 or offs[-1] != len(labels) or np.any(np.diff(offs) < 0):
                raise r.error(
                    f"inconsistent faceCompactList: offsets end at {offs[-1]}, {len(labels)} labels"
                )
            return offs, labels
        if cls != "faceList":
            raise r.error(f"unsupported faces class {cls!r}")
        if r.binary:
            raise r.error("binary faceList (non-compact) is not supported")
        n, kind = r.read_list_prefix()
        if kind != "(":
            raise r.error("expected '(' opening the face list")
        body = r._balanced_rest()
        r.expect_end()
        return _parse_face_list(r, body, n)


def _parse_face_list(r: FoamFileReader, body: bytes, n: int | None):
    """``k(a b c ...)`` per face (multi-line ``k\\n(\\n a\\n ...)`` for long faces)."""
    try:
        tok = _np_numbers(body, np.int64)
    except _ParseFailed as e:
        raise r.error(f"malformed face list: {e}") from None
    if n is not None and body.count(b"(") != n:
        raise r.error(f"face list declares {n} faces, has {body.count(b'(')}")
    if tok.size == 0:
        return np.zeros(1, np.int64), np.empty(0, np.int32)
    k = int(tok[0])
    nf = n if n is not None else body.count(b"(")
    if k >= 3 and tok.size == nf * (k + 1) and np.all(tok[:: k + 1] == k):
        sizes = np.full(nf, k, np.int64)
        labels = tok.reshape(nf, k + 1)[:, 1:].reshape(-1)
    else:  # mixed face sizes: walk the counts
        t = tok.tolist()
        sizes_l = []
        heads = []
        p = 0
        while p < len(t):
            k = t[p]
            sizes_l.append(k)
            heads.append(p)
            p += k + 1
        if p != len(t) or len(sizes_l) != nf:
            raise r.error("face list sizes do not match its labels")
        sizes = np.asarray(sizes_l, np.int64)
        heads_a = np.asarray(heads, np.int64)
        idx = np.repeat(heads_a + 1, sizes) + (
            np.arange(sizes.sum()) - np.repeat(np.cumsum(sizes) - sizes, sizes)
        )
        labels = tok[idx]
    offs = np.zeros(len(sizes) + 1, np.int64)
    np.cumsum(sizes, out=offs[1:])
    return offs, _to_label(labels, r)


_NOTE_CELLS = re.compile(r"nCells:\s*(\d+)")


def read_mesh(case_dir: str | Path, region: str | None = None) -> Mesh:
    """Read ``<case_dir>/constant[/<region>]/polyMesh`` (``case_dir`` may also be the polyMesh
    directory itself, or a ``processor<N>`` directory)."""
    base = Path(case_dir)
    if (base / "owner").exists() or (base / "owner.gz").exists():
        pm = base
    elif region:
        pm = base / "constant" / region / "polyMesh"
    else:
        pm = base / "constant" / "polyMesh"
    if not pm.is_dir():
        raise FileNotFoundError(f"no polyMesh directory: {pm}")
    points = _read_points(pm / "points")
    offs, labels = _read_faces(pm / "faces")
    owner, hdr = _read_labels(pm / "owner", "owner")
    neighbour, _ = _read_labels(pm / "neighbour", "neighbour")
    nf = len(offs) - 1
    if len(owner) != nf:
        raise FoamReadError(pm / "owner", f"{len(owner)} owners for {nf} faces")
    if len(neighbour) > nf:
        raise FoamReadError(pm / "neighbour", f"{len(neighbour)} neighbours for {nf} faces")
    if len(labels) and (labels.min() < 0 or labels.max() >= len(points)):
        raise FoamReadError(pm / "faces", "face point label out of range")
    n_cells = 0
    if len(owner):
        n_cells = int(max(owner.max(), neighbour.max() if len(neighbour) else -1)) + 1
    m = _NOTE_CELLS.search(hdr.get("note", ""))
    if m and int(m.group(1)) != n_cells:
        raise FoamReadError(
            pm / "owner", f"header note says nCells:{m.group(1)}, addressing gives {n_cells}"
        )
    return Mesh(points, offs, labels, owner, neighbour, n_cells, pm)


def read_cell_zones(path: str | Path) -> dict[str, np.ndarray]:
    """``polyMesh/cellZones`` (ASCII or binary, plain or gzip): zone name -> cell labels.

    The file is a list of ``name { type cellZone; cellLabels List<label> N (...); }``
    (OpenFOAM leaves out ``List<label>`` for an empty zone: ``cellLabels 0();``, binary
    ``cellLabels 0;``); other entries of a zone are skipped. A missing file means no zones.
    """
    try:
        p = resolve_path(path)
    except FileNotFoundError:
        return {}
    zones: dict[str, np.ndarray] = {}
    with FoamFileReader(p) as r:
        n, kind = r.read_list_prefix()
        if kind == "empty":
            return {}
        if kind != "(":
            raise r.error("cellZones: expected a list of zones")
        while True:
            r.skip_ws()
            if r.peek() == ord(")"):
                r.expect(b")")
                break
            name = _zone_name(r)
            if name in zones:
                raise r.error(f"cellZones: zone {name!r} twice")
            r.expect(b"{")
            zones[name] = _zone_labels(r, name)
        r.expect_end("cellZones")
    if n is not None and len(zones) != n:
        raise FoamReadError(p, f"cellZones: {n} zones declared, {len(zones)} found")
    return zones


def _zone_name(r: FoamFileReader) -> str:
    """A zone name: an OpenFOAM word, which may hold balanced parentheses (``bed(1)``)."""
    word = bytearray()
    depth = 0
    while True:
        c = r.peek()
        if c < 0 or (depth == 0 and (c in b" \t\n\r\f\v{")):
            break
        depth += (c == ord("(")) - (c == ord(")"))
        if depth < 0:
            break
        word.append(c)
        r._pos += 1
    if not word:
        raise r.error("cellZones: expected a zone name")
    return word.decode("utf-8", "replace")


def _zone_labels(r: FoamFileReader, name: str) -> np.ndarray:
    """The entries of one zone up to its ``}``: its ``cellLabels`` (others skipped)."""
    labels = None
    while True:
        r.skip_ws()
        c = r.peek()
        if c == ord("}"):
            r.expect(b"}")
            break
        if c == ord(";"):  # behind a skipped uniform list "N{v};"
            r.expect(b";")
            continue
        key = r.read_word()
        if key == b"cellLabels":
            r.skip_ws()
            if r.peek() == ord("L") and r.read_word() != b"List<label>":
                raise r.error(f"cellZones: zone {name!r}: cellLabels is not a List<label>")
            labels = r.read_flat_list(1, r.label_dtype, what=f"cellLabels of {name}")
            r.expect(b";")
        elif not key:
            raise r.error(f"cellZones: zone {name!r}: unexpected {chr(c)!r}")
        else:
            r._skip_entry_value()
    if labels is None:
        raise r.error(f"cellZones: zone {name!r} has no cellLabels")
    return labels
