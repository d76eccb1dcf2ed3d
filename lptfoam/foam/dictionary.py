"""OpenFOAM dictionaries (controlDict, cloud properties, ...), read and edited through foamlib.

foamlib parses the whole OpenFOAM grammar (sub-dictionaries, lists, dimensions, comments), and
edits an entry in place leaving every other byte of the file alone. foamlib is imported on
first use (it and numpy take about 0.2 s). The one exception is :func:`read_control` in the
common case: the few top-level ``keyword value;`` entries ``lptfoam run`` needs before the first
step are read from a controlDict without directives or macros by :func:`_simple_entries`, which
returns what foamlib would (tests/foam/test_dictionary.py compares them on every controlDict
at hand) or gives up, and foamlib reads it. Large lists and clouds are read by
:mod:`lptfoam.foam.lists` instead: foamlib is slow on them.
"""

from __future__ import annotations

import contextlib
import os
import re
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from lptfoam.foam.atomic import classify

__all__ = ["CONTROL_KEYS", "MissingEntry", "parse_text", "read_control", "read_value",
           "set_control", "set_entries"]  # fmt: skip

#: the controlDict entries :func:`read_control` returns
CONTROL_KEYS = (
    "application", "endTime", "deltaT", "startTime", "startFrom", "stopAt",
    "writeControl", "writeInterval", "runTimeModifiable", "adjustTimeStep",
)  # fmt: skip


class MissingEntry(KeyError):
    """A dictionary has no entry at the keyword path that was to be changed."""

    def __init__(self, path: Path, keys: tuple[str, ...]) -> None:
        self.path, self.keys = path, keys
        super().__init__(f"{path} has no entry {'/'.join(keys)!r}")

    def __str__(self) -> str:
        return str(self.args[0])


def _file(path: str | Path) -> Any:
    from foamlib import FoamFile

    return FoamFile(path)


def _plain(value: Any) -> Any:
    """A string value without its quotes (``"name"`` -> ``name``); others as foamlib gives them."""
    if isinstance(value, str) and len(value) >= 2 and value[0] == value[-1] == '"':
        return value[1:-1]
    return value


def parse_text(data: bytes) -> Any:
    """The contents of a dictionary file's text: ``{"FoamFile": header, key: value, ...}``, or
    ``{"FoamFile": header, None: data}`` for a file that holds one list (``boundary``)."""
    from foamlib import FoamFile

    return FoamFile.loads(data, include_header=True)


def read_control(case: str | Path) -> dict[str, Any]:
    """``application``, ``endTime``, ``deltaT``, ... (:data:`CONTROL_KEYS`) of a case's
    ``system/controlDict``: numbers as int/float, yes/no/on/off/true/false as bool."""
    path = Path(case) / "system" / "controlDict"
    if not path.is_file():
        raise FileNotFoundError(f"no such file: {path}")
    entries = _simple_entries(path.read_bytes())
    if entries is None:
        entries = _file(path).as_dict()
    return {k: _plain(entries[k]) for k in CONTROL_KEYS if k in entries}


_COMMENTS = re.compile(rb"//[^\n]*|/\*.*?\*/", re.S)
_ENTRY = re.compile(rb"\s*([A-Za-z_][\w.:]*)\s+([^\s;{}()\[\]\"'#$]+)\s*;")
_INT = re.compile(r"[+-]?\d+")
_FLOAT = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_BOOLS = {"yes": True, "on": True, "true": True, "no": False, "off": False, "false": False}


def _simple_entries(data: bytes) -> dict[str, Any] | None:
    """The top-level ``keyword value;`` entries of a dictionary whose value is one plain word
    or number, with foamlib's types; sub-dictionaries (quotes and directives inside them
    included) and lists of keywords lptfoam does not read are skipped. None (foamlib, then)
    for anything else at the top level: a directive, a macro, a quote, a keyword repeated."""
    text = _COMMENTS.sub(b" ", data)
    out: dict[str, Any] = {}
    pos, end = 0, len(text)
    while True:
        while pos < end and text[pos : pos + 1].isspace():
            pos += 1
        if pos >= end:
            return out
        m = _ENTRY.match(text, pos)
        if m is not None:
            key, word = m.group(1).decode(), m.group(2).decode()
            if key in out:
                return None
            out[key] = _word_value(word)
            pos = m.end()
            continue
        block = _BLOCK.match(text, pos)
        if block is None or (block.group(2) == b"(" and block.group(1).decode() in CONTROL_KEYS):
            return None
        pos = _skip_balanced(text, block.end(), block.group(2))
        if pos < 0:
            return None
        if block.group(2) == b"(":  # a list entry ends with ';'
            semi = _SEMICOLON.match(text, pos)
            if semi is None:
                return None
            pos = semi.end()


_BLOCK = re.compile(rb"\s*([A-Za-z_][\w.:]*)\s*([{(])")
_SEMICOLON = re.compile(rb"\s*;")


def _skip_balanced(text: bytes, pos: int, opening: bytes) -> int:
    """The position after the bracket that closes the one before ``pos`` (quoted strings
    skipped), or -1 if the file ends first."""
    close = b"}" if opening == b"{" else b")"
    depth, end = 1, len(text)
    while pos < end:
        ch = text[pos : pos + 1]
        if ch == b'"':
            q = text.find(b'"', pos + 1)
            if q < 0:
                return -1
            pos = q + 1
            continue
        depth += (ch == opening) - (ch == close)
        pos += 1
        if depth == 0:
            return pos
    return -1


def _word_value(word: str) -> Any:
    if word in _BOOLS:
        return _BOOLS[word]
    if _INT.fullmatch(word):
        return int(word)
    if _FLOAT.fullmatch(word):
        return float(word)
    return word


def read_value(path: str | Path, *keys: str) -> Any:
    """The value at ``keys`` (``"constantProperties", "rho0"``) of a dictionary file; KeyError
    if it has none (and foamlib's error if it cannot parse the file)."""
    return _plain(_file(path)[keys if len(keys) > 1 else keys[0]])


@contextlib.contextmanager
def _editing(path: Path) -> Iterator[Any]:
    """A foamlib file on a copy of ``path``, renamed over ``path`` once every edit is made.

    foamlib rewrites a file in place; a full disk or a kill in the middle would leave a
    truncated ``controlDict``. The copy keeps the original's bytes and permissions until the
    edited file is complete (the rename is atomic), and a failed edit leaves ``path`` as it was.
    """
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    tmp = Path(tmp_name)
    try:
        with os.fdopen(fd, "wb") as out:
            if path.is_file():
                out.write(path.read_bytes())
                os.chmod(tmp, path.stat().st_mode & 0o7777)
        if not path.is_file():
            tmp.unlink()  # foamlib writes a new file (with its header) where none exists
        f = _file(tmp)
        with f:
            yield f
        with open(tmp, "rb+") as done:
            os.fsync(done.fileno())
        os.replace(tmp, path)
    except OSError as err:
        raise classify(err, path.parent) from err
    finally:
        tmp.unlink(missing_ok=True)


def set_control(case: str | Path, **entries: Any) -> None:
    """Set top-level entries of a case's ``system/controlDict`` (created if absent), atomically."""
    with _editing(Path(case) / "system" / "controlDict") as cd:
        for k, v in entries.items():
            cd[k] = v


def set_entries(path: str | Path, entries: dict[tuple[str, ...], Any]) -> None:
    """Change existing entries of a dictionary file, ``{("solution", "maxCo"): 0.3}``, in one
    atomic write; :class:`MissingEntry` (and the file untouched) if one of them does not exist."""
    with _editing(Path(path)) as f:
        for keys in entries:
            if keys not in f:
                raise MissingEntry(Path(path), keys)
        for keys, value in entries.items():
            f[keys] = value
