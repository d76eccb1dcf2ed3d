"""Dotted paths into nested TOML/JSON data: ``injection[0].volume_fraction``.

A path is a sequence of keys and indices. ``[0]`` indexes a list (``[-1]`` the last element);
``[inlet]`` selects the element of a list of tables whose ``name`` is ``inlet`` (so
``domain.patches[inlet].velocity`` survives a reordering of the patches).
"""

from __future__ import annotations

import copy
import re
from typing import Any

Part = str | int

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_INDEX = re.compile(r"\[(-?\d+|[A-Za-z_][A-Za-z0-9_]*)\]")


class PathError(ValueError):
    """A malformed path, or one that does not lead anywhere in the data."""


def parse_path(text: str) -> tuple[Part, ...]:
    """``"a.b[0].c"`` -> ``("a", "b", 0, "c")``; a name in brackets stays a string ``"[n]"``."""
    if not isinstance(text, str) or not text:
        raise PathError("empty path")
    parts: list[Part] = []
    pos = 0
    while pos < len(text):
        if text[pos] == "[":
            m = _INDEX.match(text, pos)
            if m is None or not parts:
                raise PathError(f"malformed path {text!r} at {text[pos:]!r}")
            idx = m.group(1)
            parts.append(int(idx) if idx.lstrip("-").isdigit() else f"[{idx}]")
        else:
            if parts:
                if text[pos] != ".":
                    raise PathError(f"malformed path {text!r} at {text[pos:]!r}")
                pos += 1
            m = _NAME.match(text, pos)
            if m is None:
                raise PathError(f"malformed path {text!r} at {text[pos:]!r}")
            parts.append(m.group(0))
        pos = m.end()
    return tuple(parts)


def format_path(parts: tuple[Part, ...]) -> str:
    out = ""
    for p in parts:
        if isinstance(p, int):
            out += f"[{p}]"
        elif p.startswith("["):
            out += p
        else:
            out += ("." if out else "") + p
    return out


def _select(seq: list[Any], part: Part, where: str) -> int:
    if isinstance(part, int):
        if not -len(seq) <= part < len(seq):
            raise PathError(f"{where}: index {part} out of range ({len(seq)} element(s))")
        return part % len(seq)
    name = part[1:-1]
    for i, item in enumerate(seq):
        if isinstance(item, dict) and item.get("name") == name:
            return i
    names = [str(x.get("name")) for x in seq if isinstance(x, dict) and "name" in x]
    raise PathError(f"{where}: no element named {name!r} (names: {', '.join(names) or 'none'})")


def get_path(data: Any, parts: tuple[Part, ...]) -> Any:
    """The value at ``parts``; raises :class:`PathError` (or KeyError-like) if absent."""
    cur = data
    for i, part in enumerate(parts):
        where = format_path(parts[: i + 1])
        if isinstance(part, str) and not part.startswith("["):
            if not isinstance(cur, dict) or part not in cur:
                raise PathError(f"{where}: not found")
            cur = cur[part]
        else:
            if isinstance(cur, dict) and isinstance(part, str) and part[1:-1] in cur:
                cur = cur[part[1:-1]]
                continue
            if not isinstance(cur, list | tuple):
                raise PathError(f"{where}: not a list")
            cur = cur[_select(list(cur), part, where)]
    return cur


def set_path(data: dict[str, Any], parts: tuple[Part, ...], value: Any) -> tuple[Part, ...]:
    """Set ``parts`` to ``value`` in place, creating missing tables on the way.

    Returns the path with every list selector resolved to its index (``patches[0]``).

    Lists are never created or extended: ``injection[1]`` needs a second injection in the base.
    A single table where the schema also accepts a list (``[injection]``) is indexed as ``[0]``.
    """
    cur: Any = data
    resolved: list[Part] = []
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        where = format_path(parts[: i + 1])
        if isinstance(part, str) and not part.startswith("["):
            if not isinstance(cur, dict):
                raise PathError(f"{format_path(parts[:i])} is not a table")
            resolved.append(part)
            if last:
                cur[part] = copy.deepcopy(value)
                return tuple(resolved)
            nxt = cur.get(part)
            nxt_is_key = isinstance(parts[i + 1], str) and not str(parts[i + 1]).startswith("[")
            if nxt is None:
                if not nxt_is_key:
                    raise PathError(f"{where}: not in the base scene, so it cannot be indexed")
                nxt = cur[part] = {}
            elif isinstance(nxt, dict) and not nxt_is_key and parts[i + 1] in (0, -1):
                nxt = cur[part] = [nxt]  # a lone [table] stands for a one-element list
            elif isinstance(nxt, tuple):
                nxt = cur[part] = list(nxt)
            cur = nxt
        else:
            if not isinstance(cur, list):
                raise PathError(f"{format_path(parts[:i])} is not a list")
            j = _select(cur, part, where)
            resolved.append(j)
            if last:
                cur[j] = copy.deepcopy(value)
                return tuple(resolved)
            if isinstance(cur[j], tuple):
                cur[j] = list(cur[j])
            cur = cur[j]
    return tuple(resolved)  # pragma: no cover
