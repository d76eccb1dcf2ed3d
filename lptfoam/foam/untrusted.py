"""Files lptfoam did not write (an imported mesh): what is refused, naming the file and line.

OpenFOAM dictionaries are code: ``#include`` reads another file, ``#calc`` and ``#codeStream``
compile and run C++, ``$name`` expands an entry. Any ``#`` or ``$`` outside a comment (in a
header, a patch, a zone, a string) is refused, as are symbolic links and special files (FIFOs,
devices, sockets): a link would copy whatever it points at into the case, and reading a FIFO
never ends. A file is opened without following a link and checked to be a regular file on the
open descriptor, so it cannot be swapped for one between the check and the read.
"""

from __future__ import annotations

import io
import os
import re
import stat
from pathlib import Path

__all__ = [
    "MeshImportError",
    "UnsafeFile",
    "check_tree",
    "find_expansion",
    "found_text",
    "kind_of",
    "line_at",
    "open_regular",
]


class MeshImportError(ValueError):
    """An imported mesh cannot be read or used (the message says why)."""


class UnsafeFile(MeshImportError):
    """A file holds what lptfoam refuses to pass on (a directive, an expansion, a link)."""

    def __init__(self, path: str | Path, what: str, line: int | None = None) -> None:
        self.path, self.what, self.line = str(path), what, line
        where = f"{self.path}, line {line}" if line is not None else self.path
        super().__init__(f"{where}: {what}")


#: comments (skipped), strings, and the characters that start a directive or an expansion
_SCAN = re.compile(rb'//[^\n]*|/\*.*?(?:\*/|\Z)|"(?:[^"\\]|\\.)*"?|[#$]', re.S)


def find_expansion(text: bytes) -> tuple[int, bytes] | None:
    """Offset and token of the first ``#...`` or ``$...`` outside comments (in strings too)."""
    if b"#" not in text and b"$" not in text:
        return None  # the common case: one C-speed search
    for m in _SCAN.finditer(text):
        tok = m.group()
        if tok[:1] in (b"#", b"$"):
            return m.start(), _token_at(text, m.start())
        if tok[:1] == b'"':
            inner = re.search(rb"[#$]", tok)
            if inner is not None:
                return m.start() + inner.start(), _token_at(text, m.start() + inner.start())
    return None


def found_text(token: bytes) -> str:
    """What :class:`UnsafeFile` says of a directive or expansion ``token``."""
    shown = token[:40].decode("ascii", "replace")
    return f"found {shown!r}: directives (#...) and expansions ($...) are refused"


def _token_at(text: bytes, i: int) -> bytes:
    m = re.compile(rb'[^\s;{}()"]*').match(text, i + 1)
    return text[i : m.end() if m else i + 1][:40]


def line_at(data: bytes, offset: int) -> int:
    """1-based line number of ``offset`` in ``data``."""
    return data.count(b"\n", 0, offset) + 1


def kind_of(mode: int) -> str | None:
    """What a non-regular, non-directory file is (None for regular files and folders)."""
    if stat.S_ISREG(mode) or stat.S_ISDIR(mode):
        return None
    for test, name in ((stat.S_ISLNK, "a symbolic link"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISSOCK, "a socket"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device")):  # fmt: skip
        if test(mode):
            return name
    return "not a regular file"


def check_tree(top: Path, inner: Path) -> None:
    """Refuse a link or special file among the folders from ``top`` down to ``inner`` and among
    the entries of ``inner`` (``top`` itself may be a link: the user named it)."""
    rel = inner.relative_to(top)
    p = top
    for part in rel.parts:
        p = p / part
        _refuse_special(p, "folder")
    with os.scandir(inner) as entries:
        for e in sorted(entries, key=lambda e: e.name):
            _refuse_special(inner / e.name, "entry")


def _refuse_special(p: Path, role: str) -> None:
    try:
        mode = os.lstat(p).st_mode
    except OSError as exc:
        raise MeshImportError(f"{p}: cannot read it: {exc.strerror}") from None
    kind = kind_of(mode)
    if kind is not None:
        target = f" (to {os.readlink(p)})" if stat.S_ISLNK(mode) else ""
        raise UnsafeFile(p, f"{kind}{target}: refused in an imported mesh; copy the real {role}")


def open_regular(path: Path) -> io.BufferedReader:
    """``path`` opened for reading if it is a regular file; never follows a link, never blocks
    on a FIFO (the type is checked on the open descriptor)."""
    flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
    try:
        fd = os.open(path, flags)
    except OSError:
        if os.path.islink(path):
            raise UnsafeFile(path, "a symbolic link: refused in an imported mesh") from None
        raise
    mode = os.fstat(fd).st_mode
    if not stat.S_ISREG(mode):
        os.close(fd)
        raise UnsafeFile(path, f"{kind_of(mode)}: refused in an imported mesh")
    os.set_blocking(fd, True)
    return os.fdopen(fd, "rb")
