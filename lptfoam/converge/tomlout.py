"""A small TOML writer for the files converge writes (a sweep file, the tuned scene).

The standard library reads TOML but does not write it. Top-level tables become ``[table]``
sections, lists of tables ``[[table]]`` sections, deeper tables inline tables; comments can be
attached to keys (``comments[(table, key)]``), so the tuned scene says why each value changed.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping
from typing import Any

__all__ = ["dumps"]

_BARE = re.compile(r"^[A-Za-z0-9_-]+\Z")


def _key(k: str) -> str:
    return k if _BARE.fullmatch(k) else json.dumps(k, ensure_ascii=False)


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{_key(str(k))} = {_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def _is_table_list(v: Any) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, Mapping) for x in v)


def _lines(
    table: str, items: Mapping[str, Any], comments: Mapping[tuple[str, str], str]
) -> list[str]:
    out = []
    for k, v in items.items():
        note = comments.get((table, k))
        if note:
            out += [f"# {line}" for line in note.splitlines()]
        out.append(f"{_key(k)} = {_value(v)}")
    return out


def dumps(
    data: Mapping[str, Any],
    comments: Mapping[tuple[str, str], str] | None = None,
    header: str = "",
) -> str:
    """TOML text of ``data``; ``comments[(table, key)]`` goes above that key ("" = top level)."""
    comments = comments or {}
    out = [f"# {line}" if line else "#" for line in header.splitlines()]
    plain = {k: v for k, v in data.items() if not isinstance(v, Mapping) and not _is_table_list(v)}
    out += _lines("", plain, comments)
    for k, v in data.items():
        if isinstance(v, Mapping):
            out += ["", f"[{_key(k)}]"]
            subs = {s: x for s, x in v.items() if _is_table_list(x)}
            out += _lines(k, {s: x for s, x in v.items() if s not in subs}, comments)
            for s, rows in subs.items():
                for row in rows:
                    out += ["", f"[[{_key(k)}.{_key(s)}]]", *_lines(f"{k}.{s}", row, comments)]
        elif _is_table_list(v):
            for row in v:
                out += ["", f"[[{_key(k)}]]", *_lines(k, row, comments)]
    return "\n".join(out).lstrip("\n") + "\n"
