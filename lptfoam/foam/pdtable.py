"""Pieces of OpenFOAM ASCII lists parsed with pandas' C tokenizer.

A piece is a run of whole lines of a list body and starts with its line break: ``\\n1.5\\n2.5``
(scalars, labels), ``\\n(1 2 3)\\n(4 5 6)`` (vectors, tensors), ``\\n(x y z) c\\n(x y z) c``
(Cloud records). Each function returns arrays or raises :class:`ParseFailed`, after which the
caller parses the piece the careful way.

pandas >= 3.1 reuses one C parser per thread in its own parallel ``read_csv``
(``TextReader.load_buffer``); the same is done here when that interface exists and reads a
probe correctly, which saves the construction of a reader and a DataFrame per piece (about a
quarter of the time) and keeps most of the work outside the GIL. Otherwise every piece goes
through the public ``pandas.read_csv``.
"""

from __future__ import annotations

import io
import threading
from typing import Any

import numpy as np

__all__ = ["ParseFailed", "records", "table"]


class ParseFailed(Exception):
    """The fast path cannot read this piece (the careful path decides whether it is valid)."""


# --------------------------------------------------------------------------------------------
# one reusable parser per thread and layout


class _Local(threading.local):
    engines: dict[tuple, Any]

    def __init__(self) -> None:
        self.engines = {}
        self._text = bytearray()
        self._mask = np.empty(0, bool)

    def scratch(self, n: int) -> tuple[memoryview, np.ndarray, np.ndarray]:
        """This thread's reusable buffers for ``n`` bytes of text: the text (as a memoryview
        and as uint8) and a boolean mask (reuse saves the page faults of fresh buffers)."""
        if len(self._text) < n:
            size = max(n, 2 * len(self._text))
            self._text = bytearray(size)
            self._mask = np.empty(size, bool)
        return memoryview(self._text)[:n], np.frombuffer(self._text, np.uint8, n), self._mask[:n]


_local = _Local()
_U8 = np.arange(256, dtype=np.uint8)  # uint8 scalars, so numpy never widens the arithmetic
_reuse_ok: bool | None = None  # None: not probed yet


def _new_engine(pd, options: dict[str, Any]):
    from pandas.io.parsers.readers import TextFileReader

    return TextFileReader(
        io.BytesIO(b""), header=None, engine="c", na_filter=False, low_memory=False, **options
    )


def _engine_read(pd, key: tuple, options: dict[str, Any], data) -> dict[int, np.ndarray]:
    """Columns of ``data`` (bytes or memoryview) by the thread's parser for ``key``."""
    r = _local.engines.get(key)
    if r is None:
        r = _local.engines[key] = _new_engine(pd, options)
    eng = r._engine
    try:
        eng._reader.load_buffer(data)
        eng._first_chunk = True  # a reused parser must not take an empty piece for the end
        _, _, cols = eng.read()
    except BaseException:
        # a failed parse leaves rows or an error state behind: never reuse that parser
        # (pandas' own parallel reader drops its reader after a failed chunk too)
        _local.engines.pop(key, None)
        raise
    return cols


def _reuse(pd) -> bool:
    """Whether the reusable parser exists in this pandas and reads a probe right."""
    global _reuse_ok
    if _reuse_ok is None:
        try:
            opts = {"delimiter": " ", "names": [0, 1], "dtype": np.float64}
            got = [_engine_read(pd, ("probe",), opts, memoryview(b"1.5 2\n3 4e-3")) for _ in "ab"]
            _local.engines.pop(("probe",), None)
            _reuse_ok = all(
                np.array_equal(g[0], [1.5, 3.0]) and np.array_equal(g[1], [2.0, 4e-3]) for g in got
            )
        except Exception:  # an older/newer pandas without this interface
            _reuse_ok = False
    return _reuse_ok


def _columns(pd, key: tuple, options: dict[str, Any], data, skip: int, skip_lines: int):
    """Columns by index: the reusable parser (``skip`` leading bytes dropped) if possible,
    else ``pandas.read_csv`` (``skip_lines`` leading lines dropped)."""
    try:
        if _reuse(pd):
            return _engine_read(pd, key, options, memoryview(data)[skip:])
        kw = dict(options)
        kw["sep"] = kw.pop("delimiter")
        kw.pop("names", None)
        df = pd.read_csv(
            io.BytesIO(data), header=None, engine="c", na_filter=False, skiprows=skip_lines, **kw
        )
        return {c: df[c].to_numpy() for c in df.columns}
    except Exception as e:  # ParserError, ValueError, OverflowError, EmptyDataError ...
        raise ParseFailed(str(e)) from None


# --------------------------------------------------------------------------------------------
# layouts


def _count(data: bytes, byte: bytes) -> int:
    """Occurrences of one byte (numpy: ~4x faster than ``bytes.count`` on MB pieces), into
    this thread's scratch mask."""
    m = _local.scratch(len(data))[2]
    np.equal(np.frombuffer(data, np.uint8), _U8[byte[0]], out=m)
    return int(np.count_nonzero(m))


def table(pd, piece: bytes, ncomp: int, dtype) -> list[np.ndarray]:
    """The ``ncomp`` columns of one number per line (ncomp 1) or ``(a b c)`` per line.

    Vectors: ``(`` ends a line and ``)`` starts a comment, so the text is parsed in place;
    the piece's leading ``\\n(`` is skipped.
    """
    names = list(range(ncomp))
    if ncomp == 1:
        opts = {"delimiter": " ", "names": names, "dtype": dtype}
        cols = _columns(pd, ("flat", np.dtype(dtype).str), opts, piece, 1, 0)
    else:
        if piece[:2] != b"\n(":
            raise ParseFailed("not one '(' value per line")
        opts = {
            "delimiter": " ",
            "names": names,
            "dtype": dtype,
            "lineterminator": "(",
            "comment": ")",
        }
        cols = _columns(pd, ("vector", ncomp, np.dtype(dtype).str), opts, piece, 2, 1)
    if sorted(cols) != names:
        raise ParseFailed(f"{len(cols)} columns per line, expected {ncomp}")
    rows = len(cols[0])
    if rows != _count(piece, b"(" if ncomp > 1 else b"\n"):
        raise ParseFailed(f"{rows} rows parsed from {'(' if ncomp > 1 else 'lines'} counted")
    # text behind a ')' is a comment to the tokenizer: one ')' and ncomp - 1 spaces per row
    if ncomp > 1 and (_count(piece, b")") != rows or _count(piece, b" ") != rows * (ncomp - 1)):
        raise ParseFailed("not one '(a b c)' group per line")
    for c in names:
        if cols[c].dtype != dtype:
            raise ParseFailed(f"column {c} parsed as {cols[c].dtype}")
    return [cols[c] for c in names]


def _blank_parens(piece: bytes) -> tuple[memoryview, int, int]:
    """A copy of ``piece`` with ``(`` and ``)`` mapped to spaces, in this thread's scratch
    buffer (valid until its next call), with the number of parentheses and then of spaces.

    Branch-free numpy arithmetic over reused buffers (``d = byte - 40`` is 0 or 1 exactly for
    the parentheses; they lose ``d + 8``): about 0.6x the time of ``bytes.translate`` plus a
    count, and outside the GIL, so the threads parsing other pieces are not held up.
    """
    buf, a, m = _local.scratch(len(piece))
    src = np.frombuffer(piece, np.uint8)
    np.subtract(src, _U8[40], out=a)  # a = d
    np.less(a, _U8[2], out=m)
    parens = int(np.count_nonzero(m))
    np.add(a, _U8[8], out=a)
    np.multiply(a, m, out=a)  # a = what each byte loses
    np.subtract(src, a, out=a)
    np.equal(a, _U8[32], out=m)
    return buf, parens, int(np.count_nonzero(m))


def records(
    pd, piece: bytes, nscalar: int, nlabel: int
) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Columns of Cloud records ``(s0 .. sk) l0 .. lm``, one record per line: ``nscalar``
    float64 columns and ``nlabel`` int64 columns.

    The parentheses become spaces (no deletion), so a line reads `` s0 .. sk  l0 .. lm``:
    fields 0 and nscalar + 1 are empty and skipped by ``usecols``. With ``usecols`` pandas
    ignores surplus fields, so the layout is checked by counting: two parentheses per record
    and exactly nscalar + nlabel + 1 spaces after the mapping (OpenFOAM's layout); a line
    with an extra field, two records on a line or doubled spaces raise.
    """
    text, parens, spaces = _blank_parens(piece)
    scal_cols = list(range(1, nscalar + 1))
    lab_cols = list(range(nscalar + 2, nscalar + 2 + nlabel))
    opts: dict[str, Any] = {
        "delimiter": " ",
        "names": list(range(nscalar + nlabel + 2)),
        "usecols": scal_cols + lab_cols,
        "dtype": {c: np.float64 for c in scal_cols} | {c: np.int64 for c in lab_cols},
    }
    skip = 1 if piece[:1] == b"\n" else 0
    cols = _columns(pd, ("records", nscalar, nlabel), opts, text, skip, 0)
    if sorted(cols) != scal_cols + lab_cols:
        raise ParseFailed("not OpenFOAM's record layout")
    rows = len(cols[scal_cols[0]])
    if parens != 2 * rows or spaces != rows * (nscalar + nlabel + 1):
        raise ParseFailed("not OpenFOAM's record layout")
    for c, want in opts["dtype"].items():
        if cols[c].dtype != want:
            raise ParseFailed(f"record column {c} parsed as {cols[c].dtype}")
    return [cols[c] for c in scal_cols], [cols[c] for c in lab_cols]
