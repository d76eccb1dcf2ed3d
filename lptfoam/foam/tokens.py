"""The tokens of an OpenFOAM data file: a forward-only reader over its (decompressed) bytes.

:class:`TokenReader` parses the ``FoamFile { ... }`` header, skips comments, reads words and
locates top-level keywords; :class:`lptfoam.foam.lists.FoamFileReader` adds the list bodies.
Every inconsistency raises :class:`~lptfoam.foam.stream.FoamReadError`, which names the file.
"""

from __future__ import annotations

import gzip
from pathlib import Path
from typing import Self

import numpy as np

from .header import FoamHeader, parse_header_entries
from .stream import (
    _READ_BLOCK,
    _STREAM_ERRORS,
    FoamReadError,
    line_in_file,
    open_stream,
    resolve_path,
)
from .untrusted import UnsafeFile, find_expansion, found_text

__all__ = ["TokenReader", "read_header"]

_WS = b" \t\n\r\f\v"
_DELIMS = frozenset(b' \t\n\r\f\v;{}()[]"')


def read_header(path: str | Path) -> FoamHeader:
    """Parse only the ``FoamFile`` header of ``path`` (or ``path.gz``)."""
    with TokenReader(path) as r:
        return r.header


class TokenReader:
    """Forward-only reader over one OpenFOAM file (plain or gzip): tokens, header, entries.

    ``TokenReader(path)`` parses the header immediately; afterwards the cursor is just behind
    the header. :class:`~lptfoam.foam.lists.FoamFileReader` adds the list bodies.

    ``untrusted=True`` (a file lptfoam did not write): a link or special file is refused, and so
    is any ``#`` or ``$`` in a word, a string or the header (:mod:`lptfoam.foam.untrusted`), and
    anything but comments after the data (:meth:`expect_end`).
    """

    def __init__(self, path: str | Path, *, untrusted: bool = False) -> None:
        self.path = resolve_path(path)
        self.untrusted = untrusted
        self._f = open_stream(self.path, untrusted=untrusted)
        self._plain = not isinstance(self._f, gzip.GzipFile)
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

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def error(self, reason: str) -> FoamReadError:
        return FoamReadError(self.path, reason)

    def refuse(self, what: str, offset: int) -> UnsafeFile:
        """The error for an untrusted file holding ``what`` at stream ``offset`` (with its line)."""
        return UnsafeFile(self.path, what, line_in_file(self.path, offset))

    def check_text(self, text: bytes, start: int) -> None:
        """Refuse a directive or expansion in ``text``, which starts at stream offset ``start``."""
        found = find_expansion(text)
        if found is not None:
            off, tok = found
            raise self.refuse(found_text(tok), start + off)

    def check_word(self, word: bytes, start: int) -> None:
        if b"#" in word or b"$" in word:
            raise self.refuse(found_text(word), start)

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
        word_start = self._base + self._pos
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
        if self.untrusted:
            self.check_word(bytes(out), word_start)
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
        start = self.tell()
        text = self.read_until(b"}", limit=1 << 16)
        if self.untrusted:
            self.check_text(text, start)
            if b"{" in text:
                raise self.refuse(
                    "a sub-dictionary in the FoamFile header", start + text.find(b"{")
                )
        h = FoamHeader(parse_header_entries(text))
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
                start = self.tell()
                text = self.read_until(b'"')
                if self.untrusted:
                    self.check_text(b'"' + text + b'"', start - 1)
            else:
                w = self.read_word()
                if not w:
                    self._pos += 1

    def expect_end(self, what: str = "data") -> None:
        """Only whitespace/comments may follow (catches trailing garbage / a wrong size).

        Tolerated, as OpenFOAM ignores it: a mangled comment line starting with ``/`` (the
        shipped ``MPPICFoam/column`` ``kinematicCloudPositions`` ends with ``/ ***... //``);
        not in an untrusted file, where only comments and whitespace may follow.
        """
        self.skip_ws()
        c = self.peek()
        if c == 0x2F and not self.untrusted:  # '/'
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
