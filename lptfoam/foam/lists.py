"""OpenFOAM (v1912) lists of primitive values: the size prefix, binary bodies, ASCII bodies.

:class:`FoamFileReader` (a :class:`~lptfoam.foam.tokens.TokenReader`) reads list bodies straight
into preallocated result arrays, so peak memory stays close to the size of the arrays returned:
``N (``, ``N {value}`` and the binary empty ``0`` without parentheses.

Binary lists are raw bytes (byte order / label / scalar size from ``arch``) between ``(`` and
``)``, read with ``readinto`` into the result.  ASCII bodies go through
:mod:`lptfoam.foam.asciilist`; ``Cloud`` records (``positions``) through
:mod:`lptfoam.foam.records`.

All inconsistencies (element count that does not match the data, truncated binary data, unknown
classes, malformed numbers) raise :class:`~lptfoam.foam.stream.FoamReadError`; nothing is
silently padded or cut.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from . import asciilist
from .asciilist import MalformedList, ParseFailed, Range, map_pieces
from .stream import _READ_BLOCK, _STREAM_ERRORS, _readinto_full
from .tokens import _WS, TokenReader

__all__ = ["NCOMP", "FoamFileReader", "put_rows", "rows", "to_label"]

#: number of components of OpenFOAM primitive types
NCOMP = {
    "label": 1,
    "scalar": 1,
    "vector": 3,
    "sphericalTensor": 1,
    "symmTensor": 6,
    "tensor": 9,
}

#: the most deflate can expand its input (1032:1): bounds a gzipped file's decompressed size
_INFLATE_MAX = 1032
#: lists needing at most this many bytes are allocated without looking at the file's size
_ROOM_UNCHECKED = 1 << 22
_INT32_MAX, _INT64_MAX = 2**31 - 1, 2**63 - 1
_PAREN_RE = re.compile(rb"[()]")
_ONLY_COMMENTS = re.compile(rb"(?:\s+|//[^\n]*(?:\n|$)|/\*.*?\*/)*", re.S)


class FoamFileReader(TokenReader):
    """Forward-only reader over one OpenFOAM file (plain or gzip), with its lists.

    ``FoamFileReader(path)`` parses the header immediately; afterwards the cursor is just behind
    the header and the typed ``read_*`` methods consume the body.
    """

    def __init__(self, path: str | Path, *, untrusted: bool = False) -> None:
        self._list_bytes: int | None = None  # size of the ASCII list being read, if known
        super().__init__(path, untrusted=untrusted)

    # -- lists -------------------------------------------------------------------------------
    def check_room(self, n: int, min_bytes: int, what: str) -> None:
        """Refuse, before anything is allocated, a list of ``n`` elements of at least
        ``min_bytes`` each that the rest of the file cannot hold (a corrupt size prefix), or
        larger than the file's label type can count. (Lists of a few MB at most are not
        checked: their read finds a short file, and allocating them costs nothing.)"""
        if n > _INT32_MAX and (n > _INT64_MAX or self.label_dtype.itemsize == 4):
            raise self.error(f"{what}: a size of {n} is beyond the file's labels")
        need = n * min_bytes
        if need <= _ROOM_UNCHECKED:
            return
        size = os.fstat(self._f.fileno()).st_size
        room = size - self.tell() if self._plain else size * _INFLATE_MAX
        if need > room:
            raise self.error(
                f"{what}: {n} elements need at least {need} bytes; the rest of the file holds "
                f"{room}"
            )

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
            v = asciilist._np_numbers(text, dtype)
        except ParseFailed as e:
            raise self.error(f"bad value {text.decode('ascii', 'replace')!r}: {e}") from None
        if v.size != ncomp:
            raise self.error(
                f"value {text.decode('ascii', 'replace')!r} has {v.size} components, "
                f"expected {ncomp}"
            )
        return v

    def read_binary_into(self, out: np.ndarray, what: str = "list") -> None:
        """Fill ``out`` (C-contiguous) with the next ``out.nbytes`` raw bytes."""
        mv = out.reshape(-1).view(np.uint8).data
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
        self.check_room(n, np.dtype(dtype).itemsize * ncomp, what)
        out = np.empty(shape, dtype)
        self.read_binary_into(out, what)
        self.expect_close(n, what)
        if not out.dtype.isnative:
            out = out.astype(out.dtype.newbyteorder("="))
        return out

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

    def _ascii_pieces(self, last: bool = False) -> Iterator[bytes | Range]:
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
                while e - self._pos > asciilist.ASCII_CHUNK:
                    cut = self._buf.rfind(b"\n", self._pos, self._pos + asciilist.ASCII_CHUNK)
                    if cut <= self._pos:
                        cut = self._buf.find(b"\n", self._pos + asciilist.ASCII_CHUNK, e)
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
            if not self._more(asciilist.ASCII_CHUNK):
                raise self.error("unterminated list (no closing ')' line)")

    def _range_pieces(self, start: int, end: int) -> Iterator[Range]:
        """``[start, end)`` of the plain file cut at line breaks into ~ASCII_CHUNK ranges."""
        fd = self._f.fileno()
        a = start
        while a < end:
            b = a + asciilist.ASCII_CHUNK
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
            yield Range(fd, a, b)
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

    def _parsed(self, pieces: Iterator[bytes | Range], fn) -> Iterator:
        """The parsed pieces of the list being read (see :func:`asciilist.map_pieces`)."""
        try:
            yield from map_pieces(pieces, fn, lambda: self._list_bytes)
        except MalformedList as e:
            raise self.error(str(e)) from None

    def read_ascii_flat(
        self, n: int | None, ncomp: int, dtype: np.dtype, what="list", last=False
    ) -> np.ndarray:
        """ASCII list body of scalars/labels (ncomp 1) or vectors/tensors (``(a b c)``)."""
        is_label = np.dtype(dtype).kind in "iu"
        pdt = np.int64 if is_label else np.float64
        parts: list[np.ndarray] = []
        if n is not None:
            self.check_room(n, 2 * ncomp + (2 if ncomp > 1 else 0), what)
        out = None if n is None else np.empty((n, ncomp), pdt)
        filled = 0
        pieces = self._ascii_pieces(last)
        parse = lambda pc: asciilist.parse_flat_piece(pc, ncomp, pdt)  # noqa: E731
        for vals in self._parsed(pieces, parse):
            k = rows(vals)
            if out is None:
                parts.append(np.column_stack(vals) if isinstance(vals, list) else vals)
                continue
            if filled + k > len(out):
                raise self.error(f"{what}: more than the declared {n} elements")
            put_rows(out, filled, vals)
            filled += k
        if out is None:
            out = np.concatenate(parts) if parts else np.empty((0, ncomp), pdt)
        elif filled != n:
            raise self.error(f"{what}: declared {n} elements, found {filled}")
        if is_label:
            out = to_label(out, self.label_dtype)
        return out if ncomp > 1 else out.reshape(-1)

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
            assert n is not None  # only an ASCII "(" list comes without its size
            self.check_room(n, 0, what)
            if not uniform_ok:
                raise self.error(f"{what}: uniform 'N{{value}}' form not allowed here")
            v = self.read_uniform_value(ncomp, dtype)
            v = to_label(v, self.label_dtype) if is_label else v.astype(_native(dtype), copy=False)
            if ncomp > 1:
                return np.broadcast_to(v, (n, ncomp)).copy()
            return np.full(n, v[0], v.dtype)
        if self.binary:
            assert n is not None  # a binary list always has its size
            return self.read_binary_array(n, ncomp, dtype, what)
        out = self.read_ascii_flat(n, ncomp, dtype, what, last)
        if not is_label:
            out = out.astype(_native(dtype), copy=False)
        return out


def rows(vals: np.ndarray | list[np.ndarray]) -> int:
    """Rows of a piece's values: a 2-D block or its columns."""
    return len(vals[0]) if isinstance(vals, list) else len(vals)


def put_rows(out: np.ndarray, row: int, vals: np.ndarray | list[np.ndarray]) -> None:
    """Rows ``row ..`` of ``out`` from a 2-D block or from its columns (one copy either way)."""
    if isinstance(vals, list):
        for c, col in enumerate(vals):
            out[row : row + len(col), c] = col
    else:
        out[row : row + len(vals)] = vals


def _native(dtype: np.dtype) -> np.dtype:
    return np.dtype(dtype).newbyteorder("=")


def to_label(a: np.ndarray, label_dtype: np.dtype) -> np.ndarray:
    """int64 values -> the file's label type (int32 unless arch says label=64)."""
    want = label_dtype.newbyteorder("=")
    if a.dtype == want:
        return a
    if want.itemsize == 4 and a.size:
        lo, hi = a.min(), a.max()
        if lo < -(2**31) or hi >= 2**31:
            return a.astype(np.int64, copy=False)  # label=64 data written in ASCII
    return a.astype(want)
