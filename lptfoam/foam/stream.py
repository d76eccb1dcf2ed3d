"""Opening an OpenFOAM data file as a byte stream: ``path`` or ``path.gz``, gzip by content.

:func:`resolve_path` / :func:`open_stream`: gzip is detected from the magic bytes, so
compressed files are read transparently (``writeCompression on``); ``untrusted`` refuses links
and special files.  The tokens of the stream are :mod:`.tokens`.  Every inconsistency raises
:class:`FoamReadError`, which names the file.
"""

from __future__ import annotations

import gzip
import io
import zlib
from pathlib import Path

from .untrusted import line_at, open_regular

__all__ = [
    "FoamReadError",
    "line_in_file",
    "open_stream",
    "resolve_path",
]

_GZIP_MAGIC = b"\x1f\x8b"
_STREAM_ERRORS = (EOFError, zlib.error, gzip.BadGzipFile)
_READ_BLOCK = 1 << 16


class FoamReadError(Exception):
    """A file is malformed, truncated, inconsistent or of an unsupported kind."""

    def __init__(self, path: str | Path, reason: str) -> None:
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")


# --------------------------------------------------------------------------------------------
# paths and streams
# --------------------------------------------------------------------------------------------


def resolve_path(path: str | Path) -> Path:
    """Return ``path`` if it is a file, else ``path.gz`` if that is; raise FileNotFoundError
    (:class:`FoamReadError` if ``path`` is there but is a folder or a special file)."""
    p = Path(path)
    if p.is_file():
        return p
    gz = p.with_name(p.name + ".gz")
    if gz.is_file():
        return gz
    if p.exists():
        raise FoamReadError(p, "a directory, not a file" if p.is_dir() else "not a regular file")
    raise FileNotFoundError(f"no such OpenFOAM file: {p} (nor {gz.name})")


def open_stream(path: str | Path, *, untrusted: bool = False) -> io.BufferedIOBase:
    """Open a (possibly gzip-compressed) file for binary reading (gzip: by content).

    ``untrusted``: refuse a symbolic link or a special file (:func:`untrusted.open_regular`).
    """
    p = resolve_path(path)
    if untrusted:
        raw = open_regular(p)
        gz = raw.read(2) == _GZIP_MAGIC
        raw.seek(0)
        return _OwnedGzip(raw) if gz else raw
    with open(p, "rb") as f:
        gz = f.read(2) == _GZIP_MAGIC
    return gzip.open(p, "rb") if gz else open(p, "rb")  # noqa: SIM115


class _OwnedGzip(gzip.GzipFile):
    """A GzipFile over an open file that it closes with itself."""

    def __init__(self, raw: io.BufferedIOBase) -> None:
        super().__init__(fileobj=raw, mode="rb")
        self._raw = raw

    def close(self) -> None:
        try:
            super().close()
        finally:
            self._raw.close()


def _readinto_full(f: io.BufferedIOBase, mv: memoryview) -> int:
    """readinto until ``mv`` is full or EOF; return the number of bytes read."""
    got = 0
    n = len(mv)
    while got < n:
        r = f.readinto(mv[got:])
        if not r:
            break
        got += r
    return got


def line_in_file(path: str | Path, offset: int) -> int:
    """1-based line of the (decompressed) stream ``offset`` of a file (read again: errors only)."""
    with open_stream(path, untrusted=True) as f:
        return line_at(f.read(offset), offset)
