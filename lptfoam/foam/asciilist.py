"""ASCII list bodies: which parser reads them, the pieces they are cut into, the threads.

ASCII list bodies are cut into ~``ASCII_CHUNK`` pieces at line breaks and parsed by the first of
three backends (:func:`ascii_backend`) that accepts the piece; all round correctly:

* the compiled parser (:mod:`cparse`, built at install), which accepts exactly OpenFOAM's layout;
* the pandas C tokenizer (see :mod:`pdtable`; pandas imported lazily): for vectors ``(`` is the
  line terminator and ``)`` a comment start; ``Cloud`` records have the parentheses mapped to
  spaces first;
* ``numpy.fromstring``, the careful path for everything else (``nan``, tabs, several values
  per line), which validates the parenthesis structure.

Lists in plain files of at least ``THREADS_MIN_BYTES`` are parsed on a few threads (the first
two run outside the GIL). A piece that no backend can read raises :class:`MalformedList`; the
reader turns it into a :class:`~lptfoam.foam.stream.FoamReadError` naming the file.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import numpy.typing as npt

from . import cparse, pdtable
from .pdtable import ParseFailed

__all__ = [
    "ASCII_CHUNK",
    "BACKENDS",
    "MalformedList",
    "ParseFailed",
    "Range",
    "ascii_backend",
    "ascii_backend_status",
    "map_pieces",
    "parse_flat_piece",
    "parse_record_piece",
    "use_ascii_backend",
]

#: size of the text pieces handed to the ASCII number parser (bounds the temporary memory)
ASCII_CHUNK = 2 << 20


class MalformedList(ValueError):
    """A piece of an ASCII list that no parser reads: the list is malformed."""


_pd = None
_pd_checked = False
#: the ASCII backend forced by :func:`use_ascii_backend` (None: the fastest available)
_forced: str | None = None
BACKENDS = ("c", "pandas", "numpy")
#: smaller pieces go to numpy.fromstring (pandas' ~1 ms per call costs more there)
PANDAS_MIN_BYTES = 64 << 10


def _pandas() -> Any:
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


def ascii_backend_status() -> tuple[str, str]:
    """:func:`ascii_backend` and a note for ``lptfoam check``: the compiled parser's file name
    when it is in use, else why it is not ("" when it was merely set aside)."""
    name = ascii_backend()
    return name, cparse.library_path().name if name == "c" else cparse.why_unavailable()


def use_ascii_backend(name: str | None) -> None:
    """Force the ASCII backend ('c', 'pandas', 'numpy'; benchmarks and tests), or None to go
    back to the fastest available. 'c' alone falls back to numpy, not to pandas."""
    global _forced
    if name is not None and name not in BACKENDS:
        raise ValueError(f"ASCII backend must be one of {BACKENDS}, not {name!r}")
    if name == "c" and not cparse.available():
        raise RuntimeError(f"the compiled parser is unavailable: {cparse.why_unavailable()}")
    _forced = name


# --------------------------------------------------------------------------------------------
# the careful path: numpy
# --------------------------------------------------------------------------------------------

#: float64 holds every integer below 2^53 exactly; larger labels are re-read as integers
_EXACT_FLOAT_INT = 2.0**53
_PAREN_TO_SPACE = bytes.maketrans(b"()", b"  ")


def _np_numbers(text: bytes | bytearray | memoryview, dtype: npt.DTypeLike) -> np.ndarray:
    """Whitespace-separated numbers in ``text`` (parentheses count as whitespace), 1-D.

    Raises :class:`ParseFailed` on anything that is not a number (labels: an integer).
    """
    t = bytes(text).translate(_PAREN_TO_SPACE)
    if not t.strip():
        return np.empty(0, dtype)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            a = np.fromstring(t, dtype=np.float64, sep=" ")  # text mode: not deprecated
        except (ValueError, DeprecationWarning) as e:
            raise ParseFailed(str(e)) from None
    if np.dtype(dtype).kind in "iu":
        ai = a.astype(np.int64)
        if not np.array_equal(ai, a):
            raise ParseFailed("non-integer value in a label list")
        if a.size and np.abs(a).max() >= _EXACT_FLOAT_INT:
            return _exact_ints(t.split())
        return ai
    return a


def _exact_ints(tokens: list[bytes]) -> np.ndarray:
    """Integer tokens read exactly (labels of 2^53 and more, label=64 files)."""
    try:
        return np.array([int(t) for t in tokens], np.int64)
    except (ValueError, OverflowError) as e:
        raise ParseFailed(f"label: {e}") from None


# --------------------------------------------------------------------------------------------
# one piece: the first backend that reads it
# --------------------------------------------------------------------------------------------


def parse_flat_piece(piece: bytes, ncomp: int, pdt: npt.DTypeLike) -> np.ndarray | list[np.ndarray]:
    """The values of one piece: a ``(rows, ncomp)`` array or its ``ncomp`` columns."""
    if not piece or piece.isspace():
        return np.empty((0, ncomp), pdt)
    if _use_c() and piece[:1] == b"\n":
        is_label = pdt is np.int64
        try:
            f, i = cparse.lines(piece, ncomp > 1, 0 if is_label else ncomp, ncomp * is_label)
            return i if is_label else f
        except ParseFailed:
            pass  # unusual layout (nan/inf, tabs, several per line): pandas or numpy below
    if len(piece) >= PANDAS_MIN_BYTES and _pandas() is not None and piece[:1] in b"\n\r":
        try:
            return pdtable.table(_pandas(), piece, ncomp, pdt)
        except ParseFailed:
            pass  # unusual layout (nan/inf, tabs, several per line): careful path below
    try:
        vals = _np_numbers(piece, pdt)
    except ParseFailed as e:
        raise MalformedList(f"malformed number in list: {e}") from None
    if ncomp > 1:
        nopen = piece.count(b"(")
        if nopen != piece.count(b")") or nopen * ncomp != vals.size:
            raise MalformedList(
                f"malformed list of {ncomp}-component values ({nopen} '(' for {vals.size} numbers)"
            )
    if vals.size % ncomp:
        raise MalformedList(f"{vals.size} numbers is not a multiple of {ncomp}")
    return vals.reshape(-1, ncomp)


def parse_record_piece(piece: bytes, nscalar: int, nlabel: int) -> tuple[Any, Any]:
    """Scalars and labels of one piece of ``Cloud`` records: ``(rows, nscalar)`` and
    ``(rows, nlabel)`` arrays, or their columns."""
    ncols = nscalar + nlabel
    if not piece or piece.isspace():
        return np.empty((0, nscalar)), np.empty((0, nlabel), np.int64)
    if _use_c() and piece[:1] == b"\n":
        try:
            return cparse.lines(piece, True, nscalar, nlabel)
        except ParseFailed:
            pass
    if len(piece) >= PANDAS_MIN_BYTES and _pandas() is not None and piece[:1] in b"\n\r":
        try:
            return pdtable.records(_pandas(), piece, nscalar, nlabel)
        except ParseFailed:
            pass
    try:
        vals = _np_numbers(piece, np.float64)
    except ParseFailed as e:
        raise MalformedList(f"malformed number in record list: {e}") from None
    nopen = piece.count(b"(")
    if nopen != piece.count(b")") or nopen * ncols != vals.size:
        raise MalformedList(
            f"malformed record list ({nopen} '(' for {vals.size} numbers, {ncols} per record)"
        )
    vals = vals.reshape(-1, ncols)
    lab = vals[:, nscalar:]
    labi = lab.astype(np.int64)
    if not np.array_equal(labi, lab):
        raise MalformedList("non-integer label in record list")
    if lab.size and np.abs(lab).max() >= _EXACT_FLOAT_INT:
        tokens = bytes(piece).translate(_PAREN_TO_SPACE).split()
        label_tokens = [t for k, t in enumerate(tokens) if k % ncols >= nscalar]
        try:
            labi = _exact_ints(label_tokens).reshape(-1, nlabel)
        except ParseFailed as e:
            raise MalformedList(f"record list: {e}") from None
    return vals[:, :nscalar], labi


# --------------------------------------------------------------------------------------------
# threads
# --------------------------------------------------------------------------------------------

#: threads parsing ASCII pieces (None: as many as usable CPUs, at most 4; 1: no threads).
#: pandas' C tokenizer releases the GIL, as pandas' own parallel ``read_csv`` relies on.
ASCII_THREADS: int | None = None
#: smallest list (bytes of text) parsed on several threads (below, temporaries of the pieces in
#: flight would dominate peak memory)
THREADS_MIN_BYTES = 8 << 20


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


class Range:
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


def map_pieces(
    pieces: Iterator[bytes | Range],
    fn: Callable[[bytes], Any],
    list_bytes: Callable[[], int | None],
) -> Iterator[Any]:
    """``fn(piece)`` for each piece, in order; parsed on a small thread pool when useful.

    Threads are used for lists of at least ``THREADS_MIN_BYTES`` of text (``list_bytes()``,
    known once the first piece is out, for plain files) with at most ``threads + 1`` pieces in
    flight: each costs ~5x its text in parse temporaries (~10 MB for 2 MB of text), which keeps
    the peak under twice the result from ~1e6 values.
    """

    def call(pc: bytes | Range) -> Any:  # the read of a range happens on the parsing thread
        return fn(pc.load() if isinstance(pc, Range) else pc)

    first = next(pieces, None)
    if first is None:
        return
    size = list_bytes()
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
