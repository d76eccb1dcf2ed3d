"""The compiled parser of OpenFOAM ASCII list bodies (``cparse.c``), through ctypes.

``hatch_build.py`` compiles ``cparse.c`` into ``_cparse.so`` next to this file when lptfoam is
installed and a C compiler is present; without it :func:`available` is False and the readers
use pandas or numpy (same values, slower). ctypes releases the GIL during the call, so pieces
parse on several threads at once.

The parser accepts only OpenFOAM's own layout (one value or one ``(..)`` group per line,
single spaces) and raises :class:`~lptfoam.results.pdtable.ParseFailed` on anything else, after
which the caller reads the piece the general way.
"""

from __future__ import annotations

import ctypes
import os
from pathlib import Path

import numpy as np

from .pdtable import ParseFailed

__all__ = ["available", "lines", "library_path"]

_LIB = Path(__file__).with_name("_cparse.so")
_lib: ctypes.CDLL | None = None
_loaded = False
_f64p = np.ctypeslib.ndpointer(np.float64, flags="C_CONTIGUOUS")
_i64p = np.ctypeslib.ndpointer(np.int64, flags="C_CONTIGUOUS")


def library_path() -> Path:
    """Where the compiled parser is looked for."""
    return _LIB


def _load() -> ctypes.CDLL | None:
    global _lib, _loaded
    if not _loaded:
        _loaded = True
        if os.environ.get("LPTFOAM_NO_CPARSE") or not _LIB.is_file():
            return None
        try:
            lib = ctypes.CDLL(str(_LIB))
            fn = lib.lpt_parse_lines
            fn.restype = ctypes.c_longlong
            fn.argtypes = [
                ctypes.c_char_p,
                ctypes.c_longlong,
                ctypes.c_int,
                ctypes.c_int,
                ctypes.c_int,
                _f64p,
                _i64p,
                ctypes.c_longlong,
            ]
            lib.lpt_init.restype = ctypes.c_int
            if lib.lpt_init() == 0:
                _lib = lib
        except (OSError, AttributeError):  # a broken or foreign build: use the other paths
            _lib = None
    return _lib


def available() -> bool:
    """Whether the compiled parser is built and loads."""
    return _load() is not None


_EMPTY_F = np.empty((0, 0))
_EMPTY_I = np.empty((0, 0), np.int64)


def lines(piece: bytes, paren: bool, nf: int, ni: int) -> tuple[np.ndarray, np.ndarray]:
    """``(rows, nf)`` float64 and ``(rows, ni)`` int64 values of a piece whose every line
    (starting with its ``\\n``) is ``v`` (``paren`` False, nf + ni == 1) or
    ``(f1 .. fnf) i1 .. ini``; raises ParseFailed where the layout differs."""
    lib = _load()
    if lib is None:
        raise ParseFailed("compiled parser not built")
    if not isinstance(piece, bytes):
        piece = bytes(piece)
    n = len(piece)
    shortest = 2 + 2 * (nf + ni) if paren else 2  # "\n(" + digits and spaces + ")"
    maxrows = n // shortest + 1
    fout = np.empty((maxrows, nf)) if nf else _EMPTY_F
    iout = np.empty((maxrows, ni), np.int64) if ni else _EMPTY_I
    rows = lib.lpt_parse_lines(piece, n, int(paren), nf, ni, fout, iout, maxrows)
    if rows < 0:
        at = -1 - rows
        raise ParseFailed(f"not OpenFOAM's layout at byte {at}: {piece[at : at + 20]!r}")
    return fout[:rows], iout[:rows]
