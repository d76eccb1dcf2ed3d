"""Low-level access to OpenFOAM (v1912) data files: header, list framing and list bodies.

Everything the typed readers (:mod:`lagrangian`, :mod:`fields`, :mod:`mesh`) need is here:

* :func:`resolve_path` / :func:`open_stream`: ``path`` or ``path.gz``; gzip is detected from the
  magic bytes, so compressed files are read transparently (``writeCompression on``).
* :class:`FoamFileReader`: a forward-only reader over the (decompressed) byte stream.  It parses
  the ``FoamFile { ... }`` header, skips comments, locates top-level keywords and list prefixes
  (``N (``, ``N {value}``, binary empty ``0`` without parentheses) and reads list bodies straight
  into preallocated result arrays, so peak memory stays close to the size of the arrays returned.

Binary lists are raw bytes (byte order / label / scalar size from ``arch``) between ``(`` and
``)``, read with ``readinto`` into the result.  Binary ``Cloud`` records (``positions``,
``coordinates``) are ``"\\n(" + payload + ")"`` each; they are read into one buffer and returned
as strided views (no per-field copy).

ASCII list bodies are cut into ~``ASCII_CHUNK`` pieces at line breaks and parsed by the first of
three backends (:func:`ascii_backend`) that accepts the piece; all round correctly:

* the compiled parser (:mod:`cparse`, built at install), which accepts exactly OpenFOAM's layout;
* the pandas C tokenizer (see :mod:`pdtable`; pandas imported lazily): for vectors ``(`` is the
  line terminator and ``)`` a comment start; ``Cloud`` records have the parentheses mapped to
  spaces first;
* ``numpy.fromstring``, the careful path for everything else (``nan``, tabs, several values
  per line), which validates the parenthesis structure.

Lists in plain files of at least ``THREADS_MIN_BYTES`` are parsed on a few threads (the first
two run outside the GIL).

All inconsistencies (element count that does not match the data, truncated binary data, unknown
classes, malformed numbers) raise :class:`FoamReadError`; nothing is silently padded or cut.
"""

from __future__ import annotations

import gzip
import os
import re
import warnings
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import BinaryIO

import numpy as np

from . import cparse, pdtable

__all__ = [
    "FoamReadError",
    "FoamHeader",
    "FoamFileReader",
    "resolve_path",
    "open_stream",
    "read_header",
    "NCOMP",
    "ascii_backend",
]

#: number of components of OpenFOAM primitive types
NCOMP = {
    "label": 1,
    "scalar": 1,
    "vector": 3,
    "sphericalTensor": 1,
    "symmTensor": 6,
    "tensor": 9,
}

_GZIP_MAGIC = b"\x1f\x8b"
_STREAM_ERRORS = (EOFError, zlib.error, gzip.BadGzipFile)
_WS = b" \t\n\r\f\v"
_DELIMS = frozenset(b' \t\n\r\f\v;{}()[]"')
_HEADER_ENTRY = re.compile(rb'(\w+)\s+("(?:[^"\\]|\\.)*"|[^;]*?)\s*;')
_READ_BLOCK = 1 << 16
#: size of the text pieces handed to the ASCII number parser (bounds the temporary memory)
ASCII_CHUNK = 2 << 20
#: binary Cloud records whose framing bytes are checked (plus first and last)
RECORD_SAMPLE = 4096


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
    """Return ``path`` if it is a file, else ``path.gz`` if that is; raise FileNotFoundError."""
    p = Path(path)
    if p.is_file():
        return p
    gz = p.with_name(p.name + ".gz")
    if gz.is_file():
        return gz
    raise FileNotFoundError(f"no such OpenFOAM file: {p} (nor {gz.name})")


def open_stream(path: str | Path) -> BinaryIO:
    """Open a (possibly gzip-compressed) file for binary reading (gzip: by content)."""
    p = resolve_path(path)
    with open(p, "rb") as f:
        gz = f.read(2) == _GZIP_MAGIC
    return gzip.open(p, "rb") if gz else open(p, "rb")  # noqa: SIM115


def _readinto_full(f: BinaryIO, mv: memoryview) -> int:
    """readinto until ``mv`` is full or EOF; return the number of bytes read."""
    got = 0
    n = len(mv)
    while got < n:
        r = f.readinto(mv[got:])
        if not r:
            break
        got += r
    return got


# --------------------------------------------------------------------------------------------
# header
# --------------------------------------------------------------------------------------------


@dataclass
class FoamHeader:
    """The ``FoamFile`` dictionary of a file plus the derived binary layout."""

    entries: dict[str, str] = field(default_factory=dict)

    @property
    def format(self) -> str:
        return self.entries.get("format", "ascii")

    @property
    def is_binary(self) -> bool:
        return self.format == "binary"

    @property
    def class_name(self) -> str:
        return self.entries.get("class", "")

    @property
    def object_name(self) -> str:
        return self.entries.get("object", "")

    @property
    def arch(self) -> str:
        return self.entries.get("arch", "LSB;label=32;scalar=64")

    def _arch_parts(self) -> tuple[str, int, int]:
        a = self.arch
        order = "<"
        if "MSB" in a:
            order = ">"
        m = re.search(r"label\s*=\s*(\d+)", a)
        lab = int(m.group(1)) if m else 32
        m = re.search(r"scalar\s*=\s*(\d+)", a)
        sca = int(m.group(1)) if m else 64
        return order, lab, sca

    def label_dtype(self) -> np.dtype:
        order, lab, _ = self._arch_parts()
        if lab not in (32, 64):
            raise ValueError(f"unsupported label size {lab} in arch {self.arch!r}")
        return np.dtype(f"{order}i{lab // 8}")

    def scalar_dtype(self) -> np.dtype:
        order, _, sca = self._arch_parts()
        if sca not in (32, 64):
            raise ValueError(f"unsupported scalar size {sca} in arch {self.arch!r}")
        return np.dtype(f"{order}f{sca // 8}")


def read_header(path: str | Path) -> FoamHeader:
    """Parse only the ``FoamFile`` header of ``path`` (or ``path.gz``)."""
    with FoamFileReader(path) as r:
        return r.header


# --------------------------------------------------------------------------------------------
# ASCII number parsing
# --------------------------------------------------------------------------------------------

_pd = None
_pd_checked = False
#: the ASCII backend forced by :func:`use_ascii_backend` (None: the fastest available)
_forced: str | None = None
BACKENDS = ("c", "pandas", "numpy")


def _pandas():
    """pandas module or None (imported lazily: pandas is optional)."""
    global _pd, _pd_checked
    if _forced in ("c", "numpy"):
        return None
    if not _pd_checked:
        _pd_checked = True
        try:
            import pandas

            _pd = pandas
        except ImportError:  # pragma: no cover - depends on the environment
            _pd = None
    return _pd


def _use_c() -> bool:
    return _forced in (None, "c") and cparse.available()


def ascii_backend() -> str:
    """The parser of ASCII list bodies in use: 'c' (the compiled parser built at install),
    'pandas' (its C tokenizer) or 'numpy'. Files that the first refuses (``nan``, tabs,
    several values per line) go to the next ones."""
    if _use_c():
        return "c"
    return "pandas" if _pandas() is not None else "numpy"


def use_ascii_backend(name: str | None) -> None:
    """Force the ASCII backend ('c', 'pandas', 'numpy'; benchmarks and tests), or None to go
    back to the fastest available. 'c' alone falls back to numpy, not to pandas."""
    global _forced
    if name is not None and name not in BACKENDS:
        raise ValueError(f"ASCII backend must be one of {BACKENDS}, not {name!r}")
    if name == "c" and not cparse.available():
        raise RuntimeError(f"the compiled parser is unavailable: {cparse.why_unavailable()}")
    _forced = name


def _use_numpy_backend(flag: bool) -> None:
    """Testing hook: force (True) or release (False) the numpy-only ASCII backend."""
    use_ascii_backend("numpy" if flag else None)


_ParseFailed = pdtable.ParseFailed


def _np_numbers(text: bytes | bytearray | memoryview, dtype: np.dtype) -> np.ndarray:
    """Whitespace-separated numbers in ``text`` (parentheses count as whitespace), 1-D."""
    t = bytes(text).translate(_PAREN_TO_SPACE)
    if not t.strip():
        return np.empty(0, dtype)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            a = np.fromstring(t, dtype=np.float64, sep=" ")  # text mode: not deprecated
        except (ValueError, DeprecationWarning) as e:
            raise _ParseFailed(str(e)) from None
    if np.dtype(dtype).kind in "iu":
        ai = a.astype(np.int64)
        if not np.array_equal(ai, a):
            raise _ParseFailed("non-integer value in a label list")
        if a.size and np.abs(a).max() >= _EXACT_FLOAT_INT:
            return _exact_ints(t.split())
        return ai
    return a


#: float64 holds every integer below 2^53 exactly; larger labels are re-read as integers
_EXACT_FLOAT_INT = 2.0**53


def _exact_ints(tokens: list[bytes]) -> np.ndarray:
    """Integer tokens read exactly (labels of 2^53 and more, label=64 files)."""
    try:
        return np.array([int(t) for t in tokens], np.int64)
    except (ValueError, OverflowError) as e:
        raise _ParseFailed(f"label: {e}") from None


_PAREN_TO_SPACE = bytes.maketrans(b"()", b"  ")


# --------------------------------------------------------------------------------------------
# the reader
# --------------------------------------------------------------------------------------------


class FoamFileReader:
    """Forward-only reader over one OpenFOAM file (plain or gzip).

    ``FoamFileReader(path)`` parses the header immediately; afterwards the cursor is just behind
    the header and the typed ``read_*`` methods consume the body.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = resolve_path(path)
        self._f = open_stream(self.path)
        self._plain = not isinstance(self._f, gzip.GzipFile)
        self._list_bytes: int | None = None  # size of the ASCII list being read, if known
        self._buf: bytes = b""
        self._pos = 0
        self._base = 0  # stream offset of self._buf[0]
        self._eof = False
        try:
            self.header = self._read_header()
        except Exception:
            self.close()
            raise

    # -- context manager ---------------------------------------------------------------------
    def close(self) -> None:
        self._f.close()

    def __enter__(self) -> FoamFileReader:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def error(self, reason: str) -> FoamReadError:
        return FoamReadError(self.path, reason)

    # -- buffer ------------------------------------------------------------------------------
    def _more(self, n: int = _READ_BLOCK) -> bool:
        """Append at least one more block to the buffer; False at EOF."""
        if self._eof:
            return False
        data = self._stream_read(max(n, _READ_BLOCK))
        if not data:
            self._eof = True
            return False
        self._base += self._pos
        self._buf = self._buf[self._pos :] + data
        self._pos = 0
        return True

    def _stream_read(self, n: int) -> bytes:
        try:
            return self._f.read(n)
        except _STREAM_ERRORS as e:
            raise self.error(f"corrupt compressed data: {e}") from None

    def _drop_buffer(self, consumed_from_stream: int) -> None:
        """The buffer is used up and ``consumed_from_stream`` bytes were read past it."""
        self._base += len(self._buf) + consumed_from_stream
        self._buf, self._pos = b"", 0

    def tell(self) -> int:
        """Offset of the cursor in the (decompressed) stream."""
        return self._base + self._pos

    def _need(self, n: int) -> bool:
        """Ensure ``n`` bytes are buffered from the cursor (False if EOF comes first)."""
        while len(self._buf) - self._pos < n:
            if not self._more(n - (len(self._buf) - self._pos)):
                return False
        return True

    def peek(self) -> int:
        """Next byte (as int) without consuming it; -1 at EOF."""
        if not self._need(1):
            return -1
        return self._buf[self._pos]

    def skip_ws(self) -> None:
        """Skip whitespace, ``// ...`` and ``/* ... */`` comments."""
        while True:
            if not self._need(1):
                return
            buf, pos = self._buf, self._pos
            n = len(buf)
            while pos < n and buf[pos] in _WS:
                pos += 1
            self._pos = pos
            if pos == n:
                continue  # refill
            if buf[pos] != 0x2F:  # '/'
                return
            if not self._need(2):
                return
            buf, pos = self._buf, self._pos
            nxt = buf[pos + 1]
            if nxt == 0x2F:  # // line comment
                while True:
                    e = self._buf.find(b"\n", self._pos)
                    if e >= 0:
                        self._pos = e + 1
                        break
                    self._pos = len(self._buf)
                    if not self._more():
                        return
            elif nxt == 0x2A:  # /* block comment */
                self._pos += 2
                while True:
                    e = self._buf.find(b"*/", self._pos)
                    if e >= 0:
                        self._pos = e + 2
                        break
                    self._pos = max(self._pos, len(self._buf) - 1)
                    if not self._more():
                        raise self.error("unterminated /* comment")
            else:
                return

    def read_word(self) -> bytes:
        """A bare token (keyword, number, ``List<scalar>``) up to whitespace or a delimiter."""
        self.skip_ws()
        out = bytearray()
        while True:
            if not self._need(1):
                break
            buf, pos = self._buf, self._pos
            start = pos
            n = len(buf)
            while pos < n and buf[pos] not in _DELIMS:
                pos += 1
            out += buf[start:pos]
            self._pos = pos
            if pos < n:
                break
        return bytes(out)

    def expect(self, ch: bytes) -> None:
        self.skip_ws()
        c = self.peek()
        if c != ch[0]:
            got = "end of file" if c < 0 else repr(chr(c))
            raise self.error(f"expected {ch.decode()!r}, found {got}")
        self._pos += 1

    def read_until(self, delim: bytes, limit: int = 1 << 26) -> bytes:
        """Bytes up to (excluding) ``delim``; consumes the delimiter."""
        start_len = 0
        while True:
            e = self._buf.find(delim, self._pos + start_len)
            if e >= 0:
                out = self._buf[self._pos : e]
                self._pos = e + len(delim)
                return out
            start_len = max(0, len(self._buf) - self._pos - len(delim) + 1)
            if start_len > limit or not self._more():
                raise self.error(f"{delim.decode()!r} not found")

    # -- header ------------------------------------------------------------------------------
    def _read_header(self) -> FoamHeader:
        word = self.read_word()
        if word != b"FoamFile":
            raise self.error("no 'FoamFile' header (not an OpenFOAM data file?)")
        self.expect(b"{")
        text = self.read_until(b"}", limit=1 << 16)
        entries = {}
        for k, v in _HEADER_ENTRY.findall(text):
            v = v.strip()
            if v.startswith(b'"') and v.endswith(b'"'):
                v = v[1:-1]
            entries[k.decode("ascii", "replace")] = v.decode("ascii", "replace")
        h = FoamHeader(entries)
        if h.format not in ("ascii", "binary"):
            raise self.error(f"unknown format {h.format!r}")
        try:
            h.label_dtype()
            h.scalar_dtype()
        except ValueError as e:
            raise self.error(str(e)) from None
        return h

    @property
    def binary(self) -> bool:
        return self.header.is_binary

    @property
    def label_dtype(self) -> np.dtype:
        return self.header.label_dtype()

    @property
    def scalar_dtype(self) -> np.dtype:
        return self.header.scalar_dtype()

    # -- top-level entries -------------------------------------------------------------------
    def find_keyword(self, keys: tuple[bytes, ...]) -> bytes:
        """Advance past the first top-level keyword in ``keys``; return it.

        Other entries (``dimensions [...];``, sub-dictionaries) are skipped.  Used for
        ``internalField`` / ``value`` in field files, which OpenFOAM writes near the top.
        """
        while True:
            self.skip_ws()
            if self.peek() < 0:
                raise self.error(f"keyword {' or '.join(k.decode() for k in keys)} not found")
            word = self.read_word()
            if word in keys:
                return word
            if not word:
                raise self.error(f"unexpected {chr(self.peek())!r} at top level")
            self._skip_entry_value()

    def _skip_entry_value(self) -> None:
        depth = 0
        while True:
            self.skip_ws()
            c = self.peek()
            if c < 0:
                raise self.error("unexpected end of file inside an entry")
            if c in b"([{":
                depth += 1
                self._pos += 1
            elif c in b")]}":
                depth -= 1
                self._pos += 1
                if depth == 0 and c == ord("}"):
                    return  # end of a sub-dictionary "name { ... }"
                if depth < 0:
                    raise self.error("unbalanced brackets")
            elif c == ord(";"):
                self._pos += 1
                if depth == 0:
                    return
            elif c == ord('"'):
                self._pos += 1
                self.read_until(b'"')
            else:
                w = self.read_word()
                if not w:
                    self._pos += 1

    def expect_end(self, what: str = "data") -> None:
        """Only whitespace/comments may follow (catches trailing garbage / a wrong size).

        Tolerated, as OpenFOAM ignores it: a mangled comment line starting with ``/`` (the
        shipped ``MPPICFoam/column`` ``kinematicCloudPositions`` ends with ``/ ***... //``).
        """
        self.skip_ws()
        c = self.peek()
        if c == 0x2F:  # '/'
            return
        if c >= 0:
            tail = self._buf[self._pos : self._pos + 20]
            raise self.error(f"unexpected content after the {what}: {tail!r}")

    def read_rest(self) -> bytes:
        """Everything from the cursor to the end of the file."""
        more = self._stream_read(-1)
        rest = self._buf[self._pos :] + more
        self._drop_buffer(len(more))
        self._eof = True
        return rest

    # -- lists -------------------------------------------------------------------------------
    def read_list_prefix(self) -> tuple[int | None, str]:
        """Read ``N (`` / ``N {`` / ``(`` / binary ``0``.

        Returns ``(N, kind)`` with kind ``"("`` (cursor just behind the parenthesis), ``"{"``
        (uniform ``N{value}``) or ``"empty"`` (binary zero-size list, no parentheses).
        ``N`` is None for an ASCII list written without its size.
        """
        self.skip_ws()
        c = self.peek()
        if c == ord("("):
            if self.binary:
                raise self.error("binary list without a size prefix")
            self._pos += 1
            return None, "("
        w = self.read_word()
        if not w.isdigit():
            got = w.decode("ascii", "replace") or (chr(c) if c >= 0 else "end of file")
            raise self.error(f"expected a list size, found {got!r}")
        n = int(w)
        if self.binary:
            # binary data follows the '(' immediately: skip plain whitespace only
            if not self._need(1):
                if n == 0:
                    return 0, "empty"
                raise self.error(f"list of {n} elements: data missing")
            while self._need(1) and self._buf[self._pos] in _WS:
                self._pos += 1
            c = self.peek()
        else:
            self.skip_ws()
            c = self.peek()
        if c == ord("("):
            self._pos += 1
            return n, "("
        if c == ord("{"):
            self._pos += 1
            return n, "{"
        if n == 0 and self.binary:
            return 0, "empty"
        got = "end of file" if c < 0 else repr(chr(c))
        raise self.error(f"list of {n} elements: expected '(' or '{{', found {got}")

    def read_uniform_value(self, ncomp: int, dtype: np.dtype) -> np.ndarray:
        """Body of ``N{value}`` (cursor behind ``{``); returns the value as 1-D array."""
        text = self.read_until(b"}", limit=1 << 12)
        return self.parse_value(text, ncomp, dtype)

    def parse_value(self, text: bytes, ncomp: int, dtype: np.dtype) -> np.ndarray:
        try:
            v = _np_numbers(text, dtype)
        except _ParseFailed as e:
            raise self.error(f"bad value {text.decode('ascii', 'replace')!r}: {e}") from None
        if v.size != ncomp:
            raise self.error(
                f"value {text.decode('ascii', 'replace')!r} has {v.size} components, "
                f"expected {ncomp}"
            )
        return v

    def read_binary_into(self, out: np.ndarray, what: str = "list") -> None:
        """Fill ``out`` (C-contiguous) with the next ``out.nbytes`` raw bytes."""
        mv = memoryview(out.reshape(-1).view(np.uint8))
        total = len(mv)
        k = min(total, len(self._buf) - self._pos)
        mv[:k] = self._buf[self._pos : self._pos + k]
        self._pos += k
        if k < total:
            try:
                got = _readinto_full(self._f, mv[k:])
            except _STREAM_ERRORS as e:
                raise self.error(f"corrupt compressed data: {e}") from None
            self._drop_buffer(got)
            if k + got < total:
                raise self.error(
                    f"truncated binary {what}: {k + got} of {total} data bytes present"
                )

    def expect_close(self, n: int | None, what: str = "list") -> None:
        """The list's closing ``)`` must come right after its data (checks N)."""
        c = self.peek()
        if self.binary and c != ord(")"):
            got = "end of file" if c < 0 else f"byte {c:#04x}"
            raise self.error(
                f"binary {what} of {n} elements not followed by ')' ({got}): size prefix does "
                "not match the data, or the file's arch is wrong"
            )
        self.skip_ws()
        c = self.peek()
        if c != ord(")"):
            got = "end of file" if c < 0 else repr(chr(c))
            raise self.error(f"{what} of {n} elements: expected ')', found {got}")
        self._pos += 1

    def read_binary_array(self, n: int, ncomp: int, dtype: np.dtype, what="list") -> np.ndarray:
        """Binary contiguous list body (cursor behind ``(``); consumes the ``)``."""
        shape = (n, ncomp) if ncomp > 1 else (n,)
        out = np.empty(shape, dtype)
        self.read_binary_into(out, what)
        self.expect_close(n, what)
        if not out.dtype.isnative:
            out = out.astype(out.dtype.newbyteorder("="))
        return out

    def read_binary_records(
        self, n: int, nscalar: int, nlabel: int
    ) -> tuple[np.ndarray, np.ndarray]:
        """Binary ``Cloud`` records ``"\\n(" + nscalar scalars + nlabel labels + ")"``.

        Returns ``(scalars (n, nscalar), labels (n, nlabel))`` as strided (unaligned) views into
        one buffer holding the records -- no per-field copy, so this runs at ``read()`` speed
        and the memory held is the record bytes (``size/(size-3)`` x the arrays).  Checked: the
        data is complete, the list closes with ``\\n)`` right after record ``n`` (a wrong
        count or record size cannot pass), and the framing bytes of the first, last and
        ~``RECORD_SAMPLE`` evenly spaced records.
        """
        sdt = self.scalar_dtype
        ldt = self.label_dtype
        rec = np.dtype(
            [
                ("nl", "u1"),
                ("op", "u1"),
                ("s", sdt, (nscalar,)),
                ("l", ldt, (nlabel,)),
                ("cl", "u1"),
            ]
        )
        size = rec.itemsize
        raw = np.empty(n * size, np.uint8)
        try:
            self.read_binary_into(raw, "record list")
        except FoamReadError:
            raise self.error(
                f"truncated binary record list: fewer than {n} records of {size} bytes "
                f"(arch {self.header.arch!r})"
            ) from None
        r = raw.view(rec) if n else np.empty(0, rec)
        if n:
            idx = np.linspace(0, n - 1, min(n, RECORD_SAMPLE)).astype(np.intp)
            sample = r[idx]
            bad = (sample["nl"] != 0x0A) | (sample["op"] != 0x28) | (sample["cl"] != 0x29)
            if bad.any():
                i = int(idx[np.argmax(bad)])
                raise self.error(
                    f"binary record {i} of {n} is not framed as '\\n(' ... ')' "
                    f"({size} bytes expected per record for arch {self.header.arch!r})"
                )
        self._close_records(n)  # the list closes with "\n)"
        scal, labs = r["s"], r["l"]
        if not scal.dtype.isnative:
            scal = scal.astype(scal.dtype.newbyteorder("="))
        if not labs.dtype.isnative:
            labs = labs.astype(labs.dtype.newbyteorder("="))
        return scal, labs

    def _close_records(self, n: int) -> None:
        if not self._need(2) or self._buf[self._pos : self._pos + 2] != b"\n)":
            got = self._buf[self._pos : self._pos + 2]
            raise self.error(
                f"binary record list of {n} elements not closed by '\\n)' (found {got!r}): "
                "size prefix does not match the data"
            )
        self._pos += 2

    # -- ASCII list bodies -------------------------------------------------------------------
    def _tail_list_end(self) -> int | None:
        """Stream offset of the last ``\\n)`` of a plain file if only comments follow it."""
        if not self._plain:
            return None
        fd = self._f.fileno()
        size = os.fstat(fd).st_size
        k = min(size, _READ_BLOCK)
        tail = os.pread(fd, k, size - k)
        e = tail.rfind(b"\n)")
        if e < 0 or not _ONLY_COMMENTS.fullmatch(tail, e + 2):
            return None
        return size - k + e

    def _ascii_pieces(self, last: bool = False) -> Iterator[bytes]:
        """Pieces of an ASCII list body (cursor behind ``(``), each ending at a line break.

        Stops at (and consumes) the closing ``)`` -- for multi-line lists the first ``)`` that
        starts a line, which is how OpenFOAM terminates them; for a single-line list
        (``N(a b c)``, ``N((x y z) (x y z))``) the matching parenthesis.  ``last=True`` (the
        list is the last thing in the file, as in lagrangian and mesh files): the terminator is
        located once from the file's tail instead of searching the whole body.
        """
        self._list_bytes = None
        if not self._need(1):
            raise self.error("unterminated list")
        if self._buf[self._pos] not in b"\n\r":
            yield self._balanced_rest()
            return
        end_abs = self._tail_list_end() if last else None
        if end_abs is not None and end_abs < self.tell():
            end_abs = None
        if end_abs is not None:
            # plain file, list end known: hand out byte ranges, read by the parsing threads
            self._list_bytes = end_abs - self.tell()
            yield from self._range_pieces(self.tell(), end_abs)
            return
        while True:
            if end_abs is not None:
                e = end_abs - self._base
                if e + 2 > len(self._buf):
                    e = -1
            else:
                e = self._buf.find(b"\n)", self._pos)
            if e >= 0:
                # whole remainder of the list is buffered: hand it out in bounded pieces
                while e - self._pos > ASCII_CHUNK:
                    cut = self._buf.rfind(b"\n", self._pos, self._pos + ASCII_CHUNK)
                    if cut <= self._pos:
                        cut = self._buf.find(b"\n", self._pos + ASCII_CHUNK, e)
                        if cut < 0:
                            break
                    yield self._buf[self._pos : cut]
                    self._pos = cut
                yield self._buf[self._pos : e]
                self._pos = e + 2
                return
            cut = self._buf.rfind(b"\n")
            if cut > self._pos:
                yield self._buf[self._pos : cut]
                self._pos = cut
            if not self._more(ASCII_CHUNK):
                raise self.error("unterminated list (no closing ')' line)")

    def _range_pieces(self, start: int, end: int) -> Iterator[_Range]:
        """``[start, end)`` of the plain file cut at line breaks into ~ASCII_CHUNK ranges."""
        fd = self._f.fileno()
        a = start
        while a < end:
            b = a + ASCII_CHUNK
            if b >= end:
                b = end
            else:
                while True:  # next line break at or after b
                    w = os.pread(fd, 4096, b)
                    i = w.find(b"\n")
                    if i >= 0 or not w:
                        b = min(end, b + i) if i >= 0 else end
                        break
                    b += len(w)
            yield _Range(fd, a, b)
            a = b
        # continue behind the closing "\n)"
        self._f.seek(end + 2)
        self._buf, self._pos, self._base, self._eof = b"", 0, end + 2, False

    def _balanced_rest(self) -> bytes:
        """Text up to the parenthesis closing the list (cursor behind the opening one)."""
        depth = 1
        start = self._pos
        i = start
        while True:
            buf = self._buf
            m = _PAREN_RE.search(buf, i)
            if m is None:
                i = len(buf)
                off = self._pos
                if not self._more():
                    raise self.error("unterminated list")
                start -= off
                i -= off
                continue
            i = m.end()
            depth += 1 if m.group() == b"(" else -1
            if depth == 0:
                out = buf[start : i - 1]
                self._pos = i
                return out

    def read_ascii_flat(
        self, n: int | None, ncomp: int, dtype: np.dtype, what="list", last=False
    ) -> np.ndarray:
        """ASCII list body of scalars/labels (ncomp 1) or vectors/tensors (``(a b c)``)."""
        is_label = np.dtype(dtype).kind in "iu"
        pdt = np.int64 if is_label else np.float64
        parts: list[np.ndarray] = []
        out = None if n is None else np.empty((n, ncomp), pdt)
        filled = 0
        pieces = self._ascii_pieces(last)
        parse = lambda pc: self._parse_flat_piece(pc, ncomp, pdt)  # noqa: E731
        for vals in _map_pieces(pieces, parse, self):
            k = _rows(vals)
            if out is None:
                parts.append(np.column_stack(vals) if isinstance(vals, list) else vals)
                continue
            if filled + k > n:
                raise self.error(f"{what}: more than the declared {n} elements")
            _put(out, filled, vals)
            filled += k
        if out is None:
            out = np.concatenate(parts) if parts else np.empty((0, ncomp), pdt)
        elif filled != n:
            raise self.error(f"{what}: declared {n} elements, found {filled}")
        if is_label:
            out = _to_label(out, self)
        return out if ncomp > 1 else out.reshape(-1)

    def _parse_flat_piece(self, piece: bytes, ncomp: int, pdt) -> np.ndarray | list[np.ndarray]:
        """The values of one piece: a ``(rows, ncomp)`` array or its ``ncomp`` columns."""
        if not piece or piece.isspace():
            return np.empty((0, ncomp), pdt)
        if _use_c() and piece[:1] == b"\n":
            is_label = pdt is np.int64
            try:
                f, i = cparse.lines(piece, ncomp > 1, 0 if is_label else ncomp, ncomp * is_label)
                return i if is_label else f
            except _ParseFailed:
                pass  # unusual layout (nan/inf, tabs, several per line): pandas or numpy below
        if len(piece) >= PANDAS_MIN_BYTES and _pandas() is not None and piece[:1] in b"\n\r":
            try:
                return pdtable.table(_pandas(), piece, ncomp, pdt)
            except _ParseFailed:
                pass  # unusual layout (nan/inf, tabs, several per line): careful path below
        try:
            vals = _np_numbers(piece, pdt)
        except _ParseFailed as e:
            raise self.error(f"malformed number in list: {e}") from None
        if ncomp > 1:
            nopen = piece.count(b"(")
            if nopen != piece.count(b")") or nopen * ncomp != vals.size:
                raise self.error(
                    f"malformed list of {ncomp}-component values ({nopen} '(' for "
                    f"{vals.size} numbers)"
                )
        if vals.size % ncomp:
            raise self.error(f"{vals.size} numbers is not a multiple of {ncomp}")
        return vals.reshape(-1, ncomp)

    def read_ascii_records(
        self, n: int | None, nscalar: int, nlabel: int, last: bool = True
    ) -> tuple[np.ndarray, np.ndarray]:
        """ASCII ``Cloud`` records ``(s0 .. sk) l0 .. lm`` one per line."""
        if n is None:
            raise self.error("Cloud record list without a size")
        scal = np.empty((n, nscalar), np.float64)
        # labels go straight into the file's label type (int32 unless label=64), widened to
        # int64 only if a value does not fit (label=64 data written in ASCII)
        labs = np.empty((n, nlabel), self.label_dtype.newbyteorder("="))
        done = 0
        pieces = self._ascii_pieces(last)
        fn = lambda pc: self._parse_record_piece(pc, nscalar, nlabel)  # noqa: E731
        for s_vals, l_vals in _map_pieces(pieces, fn, self):
            k = _rows(s_vals)
            if done + k > n:
                raise self.error(f"record list: more than the declared {n} records")
            cols = l_vals if isinstance(l_vals, list) else [l_vals]
            narrow = labs.dtype.itemsize == 4 and k
            if narrow and any(c.min() < -(2**31) or c.max() >= 2**31 for c in cols):
                labs = labs.astype(np.int64)
            _put(scal, done, s_vals)
            _put(labs, done, l_vals)
            done += k
        if done != n:
            raise self.error(f"record list: declared {n} records, found {done}")
        return scal, labs

    def _parse_record_piece(self, piece: bytes, nscalar: int, nlabel: int) -> tuple:
        """Scalars and labels of one piece of records: ``(rows, nscalar)`` and
        ``(rows, nlabel)`` arrays, or their columns."""
        ncols = nscalar + nlabel
        if not piece or piece.isspace():
            return np.empty((0, nscalar)), np.empty((0, nlabel), np.int64)
        if _use_c() and piece[:1] == b"\n":
            try:
                return cparse.lines(piece, True, nscalar, nlabel)
            except _ParseFailed:
                pass
        if len(piece) >= PANDAS_MIN_BYTES and _pandas() is not None and piece[:1] in b"\n\r":
            try:
                return pdtable.records(_pandas(), piece, nscalar, nlabel)
            except _ParseFailed:
                pass
        try:
            vals = _np_numbers(piece, np.float64)
        except _ParseFailed as e:
            raise self.error(f"malformed number in record list: {e}") from None
        nopen = piece.count(b"(")
        if nopen != piece.count(b")") or nopen * ncols != vals.size:
            raise self.error(
                f"malformed record list ({nopen} '(' for {vals.size} numbers, {ncols} per record)"
            )
        vals = vals.reshape(-1, ncols)
        lab = vals[:, nscalar:]
        labi = lab.astype(np.int64)
        if not np.array_equal(labi, lab):
            raise self.error("non-integer label in record list")
        if lab.size and np.abs(lab).max() >= _EXACT_FLOAT_INT:
            tokens = bytes(piece).translate(_PAREN_TO_SPACE).split()
            label_tokens = [t for k, t in enumerate(tokens) if k % ncols >= nscalar]
            try:
                labi = _exact_ints(label_tokens).reshape(-1, nlabel)
            except _ParseFailed as e:
                raise self.error(f"record list: {e}") from None
        return vals[:, :nscalar], labi

    # -- generic list ------------------------------------------------------------------------
    def read_flat_list(
        self,
        ncomp: int,
        dtype: np.dtype,
        what: str = "list",
        uniform_ok: bool = True,
        last: bool = False,
    ) -> np.ndarray:
        """A whole list ``N(...)`` / ``N{v}`` / binary, of a primitive type; returns the array.

        ``last=True`` promises that only comments follow the list (speeds up ASCII reading).
        """
        n, kind = self.read_list_prefix()
        is_label = np.dtype(dtype).kind in "iu"
        if kind == "empty":
            return np.empty((0, ncomp) if ncomp > 1 else 0, _native(dtype))
        if kind == "{":
            if not uniform_ok:
                raise self.error(f"{what}: uniform 'N{{value}}' form not allowed here")
            v = self.read_uniform_value(ncomp, dtype)
            v = _to_label(v, self) if is_label else v.astype(_native(dtype), copy=False)
            if ncomp > 1:
                return np.broadcast_to(v, (n, ncomp)).copy()
            return np.full(n, v[0], v.dtype)
        if self.binary:
            return self.read_binary_array(n, ncomp, dtype, what)
        out = self.read_ascii_flat(n, ncomp, dtype, what, last)
        if not is_label:
            out = out.astype(_native(dtype), copy=False)
        return out


_PAREN_RE = re.compile(rb"[()]")


#: threads parsing ASCII pieces (None: as many as usable CPUs, at most 4; 1: no threads).
#: pandas' C tokenizer releases the GIL, as pandas' own parallel ``read_csv`` relies on.
ASCII_THREADS: int | None = None
#: smallest list (bytes of text) parsed on several threads (below, temporaries of the pieces in
#: flight would dominate peak memory)
THREADS_MIN_BYTES = 8 << 20
#: smaller pieces go to numpy.fromstring (pandas' ~1 ms per call costs more there)
PANDAS_MIN_BYTES = 64 << 10


def _n_threads() -> int:
    if ASCII_THREADS is not None:
        return max(1, int(ASCII_THREADS))
    if not _use_c() and _pandas() is None:
        return 1  # numpy.fromstring holds the GIL
    try:
        ncpu = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - non-Linux
        ncpu = os.cpu_count() or 1
    return max(1, min(4, ncpu))


class _Range:
    """A byte range of a plain file, read (``os.pread``, GIL released) by whoever parses it."""

    __slots__ = ("fd", "start", "stop")

    def __init__(self, fd: int, start: int, stop: int) -> None:
        self.fd, self.start, self.stop = fd, start, stop

    def load(self) -> bytes:
        n = self.stop - self.start
        data = os.pread(self.fd, n, self.start)
        if len(data) != n:
            raise OSError(f"short read at offset {self.start}")
        return data


def _map_pieces(pieces: Iterator[bytes | _Range], fn, reader: FoamFileReader):
    """``fn(piece)`` for each piece, in order; parsed on a small thread pool when useful.

    Threads are used for lists of at least ``THREADS_MIN_BYTES`` of text in a plain file, with
    at most ``threads + 1`` pieces in flight: each costs ~5x its text in parse temporaries
    (~10 MB for 2 MB of text), which keeps the peak under twice the result from ~1e6 values.
    """

    def call(pc):  # the read of a range happens on the parsing thread
        return fn(pc.load() if isinstance(pc, _Range) else pc)

    first = next(pieces, None)
    if first is None:
        return
    size = getattr(reader, "_list_bytes", None)
    nthreads = _n_threads() if size is not None and size >= THREADS_MIN_BYTES else 1
    second = next(pieces, None)
    if second is None or nthreads == 1:
        yield call(first)
        if second is not None:
            yield call(second)
            for pc in pieces:
                yield call(pc)
        return
    from collections import deque
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(nthreads, thread_name_prefix="lptfoam-ascii") as ex:
        pending = deque([ex.submit(call, first), ex.submit(call, second)])
        try:
            for pc in pieces:
                if len(pending) > nthreads:
                    yield pending.popleft().result()
                pending.append(ex.submit(call, pc))
            while pending:
                yield pending.popleft().result()
        finally:
            for f in pending:
                f.cancel()


_ONLY_COMMENTS = re.compile(rb"(?:\s+|//[^\n]*(?:\n|$)|/\*.*?\*/)*", re.S)


def _rows(vals: np.ndarray | list[np.ndarray]) -> int:
    """Rows of a piece's values: a 2-D block or its columns."""
    return len(vals[0]) if isinstance(vals, list) else len(vals)


def _put(out: np.ndarray, row: int, vals: np.ndarray | list[np.ndarray]) -> None:
    """Rows ``row ..`` of ``out`` from a 2-D block or from its columns (one copy either way)."""
    if isinstance(vals, list):
        for c, col in enumerate(vals):
            out[row : row + len(col), c] = col
    else:
        out[row : row + len(vals)] = vals


def _native(dtype: np.dtype) -> np.dtype:
    return np.dtype(dtype).newbyteorder("=")


def _to_label(a: np.ndarray, reader: FoamFileReader) -> np.ndarray:
    """int64 values -> the file's label type (int32 unless arch says label=64)."""
    want = reader.label_dtype.newbyteorder("=")
    if a.dtype == want:
        return a
    if want.itemsize == 4 and a.size:
        lo, hi = a.min(), a.max()
        if lo < -(2**31) or hi >= 2**31:
            return a.astype(np.int64, copy=False)  # label=64 data written in ASCII
    return a.astype(want)
