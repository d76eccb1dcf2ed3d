"""gmsh meshes: the 2.2 ASCII files ``gmshToFoam`` reads, read the way it reads them.

``gmshToFoam`` (v1912) reads a file line by line. Between sections it takes the *first word*
of a line as the section header (``$PhysicalNames //`` is ``$PhysicalNames``), skips unknown
sections up to a line that starts with ``$End``, reads every ``$PhysicalNames`` section it
meets and keeps the *first* name it sees for a physical tag, whatever the dimension. lptfoam
must know the patch and zone names OpenFOAM will get, so :func:`read_msh22` follows the same
rules and refuses what could be read two ways: a second section of a kind, two names for one
tag, a header that is not a plain ``$Name``, a blank line between sections (gmshToFoam crashes
on it), a name line that is not ``dim tag "name"`` with single spaces, and a name that is not a
plain OpenFOAM word. Files in other formats are converted through meshio.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .untrusted import MeshImportError, UnsafeFile, open_regular

__all__ = ["ELEMENTS", "GmshMesh", "is_msh22", "read_meshio", "read_msh22", "write_msh22"]

#: gmsh element type -> (nodes, dimension) of the linear elements gmshToFoam reads
ELEMENTS = {
    15: (1, 0),  # point
    1: (2, 1),  # line
    2: (3, 2),  # triangle
    3: (4, 2),  # quadrangle
    4: (4, 3),  # tetrahedron
    5: (8, 3),  # hexahedron
    6: (6, 3),  # prism
    7: (5, 3),  # pyramid
}
MESHIO_TYPES = {"vertex": 15, "line": 1, "triangle": 2, "quad": 3, "tetra": 4,
                "hexahedron": 5, "wedge": 6, "pyramid": 7}  # fmt: skip
#: a physical name lptfoam accepts: a plain OpenFOAM word
WORD = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
_HEADER = re.compile(r"\$[A-Za-z]+")
#: section header -> (section, the end tags gmshToFoam accepts)
_SECTIONS = {
    "$MeshFormat": ("MeshFormat", ("$EndMeshFormat",)),
    "$PhysicalNames": ("PhysicalNames", ("$EndPhysicalNames",)),
    "$Nodes": ("Nodes", ("$EndNodes", "$ENDNOD")),
    "$NOD": ("Nodes", ("$EndNodes", "$ENDNOD")),
    "$Elements": ("Elements", ("$EndElements", "$ENDELM")),
    "$ELM": ("Elements", ("$EndElements", "$ENDELM")),
}
#: a physical-name line as gmshToFoam reads it (it counts the spaces: exactly two)
_NAME_LINE = re.compile(r'(\d+) (\d+) "([^"]*)"\r?')


@dataclass
class GmshMesh:
    """Nodes and linear elements of a gmsh mesh with their physical groups."""

    nodes: np.ndarray  #: (N, 3)
    #: element type -> (connectivity (E, k) as 0-based node rows, physical tag (E,))
    elements: dict[int, tuple[np.ndarray, np.ndarray]]
    #: (dimension, tag) -> name
    names: dict[tuple[int, int], str] = field(default_factory=dict)

    def group_name(self, dim: int, tag: int) -> str:
        return self.names.get((dim, tag), f"physical{tag}" if dim < 3 else f"zone{tag}")


@dataclass
class _Section:
    line: int  #: 1-based line of the header
    body: list[str]  #: the lines between the header and the end tag
    first: int  #: 1-based line of body[0]


def read_msh22(path: str | Path) -> GmshMesh:
    """Read a gmsh 2.2 ASCII file (the format gmshToFoam reads); :class:`MeshImportError`
    (naming the file and the line) for anything gmshToFoam would read otherwise."""
    path = Path(path)
    try:
        with open_regular(path) as f:
            data = f.read()
    except UnsafeFile:
        raise
    except OSError as exc:
        raise MeshImportError(f"cannot read {path}: {exc.strerror}") from None
    return parse_msh22(data, path)


def parse_msh22(data: bytes, path: Path) -> GmshMesh:
    """:func:`read_msh22` of the bytes ``data`` of the file ``path``."""
    lines = data.decode("utf-8", errors="replace").split("\n")
    sections = _sections(lines, path)
    fmt = sections.get("MeshFormat")
    words = fmt.body[0].split() if fmt is not None and fmt.body else []
    if len(words) < 2 or not words[0].startswith("2") or words[1] != "0":
        raise MeshImportError(f"{path}: not a gmsh 2.2 ASCII file")
    if "Nodes" not in sections or "Elements" not in sections:
        raise MeshImportError(f"{path}: no $Nodes or $Elements section")
    names = _physical_names(sections.get("PhysicalNames"), path)
    nodes, index = _nodes(sections["Nodes"], path)
    return GmshMesh(nodes, _elements(sections["Elements"], index, path), names)


def _sections(lines: list[str], path: Path) -> dict[str, _Section]:
    """The sections gmshToFoam reads, found the way it finds them."""
    found: dict[str, _Section] = {}
    i, n = 0, len(lines)
    while i < n:
        text = lines[i].strip()
        if not text:
            if any(ln.strip() for ln in lines[i:]):
                raise MeshImportError(
                    f"{path}, line {i + 1}: a blank line between sections (gmshToFoam stops "
                    "there or crashes)"
                )
            break
        tag = text.split()[0]
        if not _HEADER.fullmatch(tag):
            raise MeshImportError(
                f"{path}, line {i + 1}: {text[:40]!r} is not a section header such as $Nodes"
            )
        if tag not in _SECTIONS:  # skipped, as gmshToFoam skips it: up to a "$End..." line
            i += 1
            while i < n and not lines[i].startswith("$End"):
                i += 1
            i += 1
            continue
        name, ends = _SECTIONS[tag]
        if name in found:
            raise MeshImportError(
                f"{path}, line {i + 1}: a second {name} section (the first is at line "
                f"{found[name].line}); gmshToFoam would read both: refused"
            )
        size = 1 if name == "MeshFormat" else _count(lines, i + 1, path) + 1
        end = i + 1 + size
        if end >= n or not lines[end].split() or lines[end].split()[0] not in ends:
            raise MeshImportError(
                f"{path}, line {min(end, n - 1) + 1}: expected {ends[0]} closing the section "
                f"of line {i + 1}"
            )
        found[name] = _Section(i + 1, lines[i + 1 : end], i + 2)
        i = end + 1
    return found


def _count(lines: list[str], i: int, path: Path) -> int:
    text = lines[i].strip() if i < len(lines) else ""
    if not text.isdigit():
        raise MeshImportError(f"{path}, line {i + 1}: expected a count, found {text[:40]!r}")
    return int(text)


def _physical_names(sec: _Section | None, path: Path) -> dict[tuple[int, int], str]:
    """``(dim, tag) -> name``; a tag has one name (gmshToFoam keys names by tag alone)."""
    names: dict[tuple[int, int], str] = {}
    by_tag: dict[int, tuple[str, int]] = {}
    if sec is None:
        return names
    for k, row in enumerate(sec.body[1:]):
        line = sec.first + 1 + k
        m = _NAME_LINE.fullmatch(row)
        if m is None:
            raise MeshImportError(
                f'{path}, line {line}: {row[:60]!r} is not `dim tag "name"` with single '
                "spaces, the form gmshToFoam reads"
            )
        dim, tag, name = int(m.group(1)), int(m.group(2)), m.group(3)
        if not WORD.fullmatch(name):
            raise MeshImportError(
                f"{path}, line {line}: physical group name {name!r} is not an OpenFOAM word "
                "(a letter, then letters, digits or '_')"
            )
        if tag in by_tag and by_tag[tag][0] != name:
            raise MeshImportError(
                f"{path}, line {line}: physical tag {tag} is named {name!r} here and "
                f"{by_tag[tag][0]!r} on line {by_tag[tag][1]}; gmshToFoam keeps the first"
            )
        by_tag.setdefault(tag, (name, line))
        names[(dim, tag)] = name
    return names


def _nodes(sec: _Section, path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Node coordinates (N, 3) and the row of each gmsh node id (-1: none)."""
    rows = sec.body[1:]
    try:
        raw = np.array([r.split() for r in rows], dtype=float).reshape(-1, 4)
    except ValueError:
        raise MeshImportError(f"{path}: malformed $Nodes (line {sec.first})") from None
    ids = raw[:, 0].astype(np.int64)
    if len(ids) and (ids.min() < 0 or not np.array_equal(ids, raw[:, 0])):
        raise MeshImportError(f"{path}: malformed node ids in $Nodes (line {sec.first})")
    index = np.full(int(ids.max()) + 1 if len(ids) else 1, -1, np.int64)
    index[ids] = np.arange(len(ids))
    return raw[:, 1:4].copy(), index


def _elements(
    sec: _Section, index: np.ndarray, path: Path
) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    by_type: dict[int, tuple[list[list[int]], list[int]]] = {}
    for k, r in enumerate(sec.body[1:]):
        try:
            t = [int(x) for x in r.split()]
            etype, ntags = t[1], t[2]
        except (ValueError, IndexError):
            raise MeshImportError(f"{path}, line {sec.first + 1 + k}: malformed element") from None
        if etype not in ELEMENTS:
            raise MeshImportError(
                f"{path}: element type {etype} (higher order?) is not read by gmshToFoam; "
                "use linear elements"
            )
        conn = t[3 + ntags :]
        if len(conn) != ELEMENTS[etype][0]:
            raise MeshImportError(f"{path}, line {sec.first + 1 + k}: malformed element")
        lst = by_type.setdefault(etype, ([], []))
        lst[0].append(conn)
        lst[1].append(t[3] if ntags > 0 else 0)
    elements = {}
    for etype, (conns, phys) in by_type.items():
        c = np.asarray(conns, np.int64)
        if c.size and (c.min() < 0 or c.max() >= len(index) or np.any(index[c] < 0)):
            raise MeshImportError(f"{path}: an element refers to an unknown node")
        elements[etype] = (index[c], np.asarray(phys, np.int64))
    return elements


def write_msh22(mesh: GmshMesh, path: str | Path) -> None:
    """Write ``mesh`` as gmsh 2.2 ASCII (physical and elementary tag both the physical tag)."""
    out = ["$MeshFormat", "2.2 0 8", "$EndMeshFormat"]
    if mesh.names:
        out += ["$PhysicalNames", str(len(mesh.names))]
        out += [f'{d} {t} "{n}"' for (d, t), n in sorted(mesh.names.items())]
        out.append("$EndPhysicalNames")
    out += ["$Nodes", str(len(mesh.nodes))]
    out += [f"{i + 1} {x:.12g} {y:.12g} {z:.12g}" for i, (x, y, z) in enumerate(mesh.nodes)]
    out += ["$EndNodes", "$Elements"]
    rows = []
    # lower dimensions first, as gmsh writes them
    for etype in sorted(mesh.elements, key=lambda t: (ELEMENTS[t][1], t)):
        conn, phys = mesh.elements[etype]
        for c, p in zip(conn, phys, strict=True):
            nodes = " ".join(str(int(n) + 1) for n in c)
            rows.append(f"{etype} 2 {int(p)} {int(p)} {nodes}")
    out.append(str(len(rows)))
    out += [f"{i + 1} {r}" for i, r in enumerate(rows)]
    out.append("$EndElements")
    Path(path).write_text("\n".join(out) + "\n", encoding="utf-8")


def read_meshio(path: Path) -> GmshMesh:
    """Any file meshio reads; boundary groups from gmsh:physical tags or cell sets."""
    try:
        import meshio
    except ImportError:
        raise MeshImportError(
            f"{path}: reading this format needs meshio (pip install meshio); gmsh 2.2 ASCII "
            "files and polyMesh directories are read without it"
        ) from None
    try:
        m = meshio.read(path)
    except Exception as exc:  # meshio raises many kinds
        raise MeshImportError(f"{path}: meshio cannot read it: {exc}") from None
    names: dict[tuple[int, int], str] = {}
    phys_data = m.cell_data.get("gmsh:physical")
    for name, (tag, dim) in (getattr(m, "field_data", None) or {}).items():
        names[(int(dim), int(tag))] = name
    tags = [np.zeros(len(b.data), np.int64) for b in m.cells]
    if phys_data is not None:
        tags = [np.asarray(t, np.int64) for t in phys_data]
    elif m.cell_sets:
        next_tag = 1
        for name, per_block in m.cell_sets.items():
            for k, sel in enumerate(per_block):
                if sel is None or len(sel) == 0:
                    continue
                dim = ELEMENTS[MESHIO_TYPES.get(m.cells[k].type, 15)][1]
                tags[k][np.asarray(sel, np.int64)] = next_tag
                names[(dim, next_tag)] = name
            next_tag += 1
    elements: dict[int, tuple[list[np.ndarray], list[np.ndarray]]] = {}
    for block, t in zip(m.cells, tags, strict=True):
        etype = MESHIO_TYPES.get(block.type)
        if etype is None:
            raise MeshImportError(
                f"{path}: cells of type {block.type!r} cannot go through gmshToFoam "
                f"(linear {', '.join(MESHIO_TYPES)} only)"
            )
        lst = elements.setdefault(etype, ([], []))
        lst[0].append(np.asarray(block.data, np.int64))
        lst[1].append(t)
    pts = np.zeros((len(m.points), 3))
    pts[:, : m.points.shape[1]] = m.points
    bad = [n for n in names.values() if not WORD.fullmatch(n)]
    if bad:
        raise MeshImportError(
            f"{path}: physical group name {bad[0]!r} is not an OpenFOAM word (a letter, then "
            "letters, digits or '_')"
        )
    return GmshMesh(
        pts, {k: (np.concatenate(c), np.concatenate(p)) for k, (c, p) in elements.items()}, names
    )


def is_msh22(path: Path) -> bool:
    """gmsh 2.x ASCII (what gmshToFoam reads)."""
    with open_regular(path) as f:
        head = f.read(200)
    return re.match(rb"\s*\$MeshFormat\s+2\.\d+\s+0\s", head) is not None
