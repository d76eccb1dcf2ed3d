"""Change one ``keyword value;`` entry of an OpenFOAM dictionary text in place, fast.

foamlib parses a whole file (about 20 ms for a cloud properties file); writing 1000 cases with
raw entries would spend most of its time there. :func:`set_entry` scans the text once (comments,
strings, braces and parentheses understood), replaces only the value of the entry at the given
keyword path and leaves every other byte alone. The value is formatted by
:func:`lptfoam.case.formatter.foam_value`, the one formatter of every value lptfoam writes.
Anything it does not understand (``#include``, ``$macro`` keywords, a missing keyword, a
sub-dictionary where a value is expected) raises :class:`EditError`, and the caller falls back to
foamlib.
"""

from __future__ import annotations

import re

from lptfoam.case.formatter import foam_value

_TOKEN = re.compile(
    r'(?P<ws>\s+)|(?P<lc>//[^\n]*)|(?P<bc>/\*.*?\*/)|(?P<str>"(?:[^"\\]|\\.)*")'
    r"|(?P<punct>[{}();])|(?P<word>[^\s{}();\"]+)",
    re.S,
)


class EditError(ValueError):
    """The entry cannot be changed safely by the scanner."""


def _tokens(text: str) -> list[tuple[str, str, int, int]]:
    out = []
    pos = 0
    for m in _TOKEN.finditer(text):
        if m.start() != pos:
            raise EditError(f"cannot scan the text at offset {pos}")
        pos = m.end()
        kind = m.lastgroup or ""
        if kind in ("ws", "lc", "bc"):
            continue
        out.append((kind, m.group(), m.start(), m.end()))
    if pos != len(text):
        raise EditError("unscanned text at the end")
    return out


def set_entry(text: str, keys: tuple[str, ...], value: object) -> str:
    """``text`` with the value of ``keys`` (``("solution", "maxCo")``) set to ``value``."""
    toks = _tokens(text)
    if any(t[1].startswith("#") or t[1].startswith("$") for t in toks if t[0] == "word"):
        raise EditError("directives or macros in the file")
    new = foam_value(value)
    path: list[str] = []  # dictionaries we are in
    i, n = 0, len(toks)
    while i < n:
        kind, tok, start, _ = toks[i]
        if kind == "punct" and tok == "}":
            if not path:
                raise EditError("unbalanced '}'")
            path.pop()
            i += 1
            continue
        if kind != "word":
            raise EditError(f"unexpected {tok!r} at offset {start}")
        if i + 1 < n and toks[i + 1][1] == "{":
            path.append(tok)
            i += 2
            continue
        # an entry: keyword value... ; (parentheses may nest, braces inside them too)
        j, depth = i + 1, 0
        while j < n:
            t = toks[j][1]
            if toks[j][0] == "punct":
                if t == "(":
                    depth += 1
                elif t == ")":
                    depth -= 1
                elif t == ";" and depth == 0:
                    break
            j += 1
        if j >= n:
            raise EditError(f"entry {tok!r} has no ';'")
        if tuple(path) == keys[:-1] and tok == keys[-1]:
            if toks[i + 1][2] == toks[i][3]:  # 'div(phi,U)': the keyword goes on; not ours
                raise EditError(f"keyword {tok!r} runs into {toks[i + 1][1]!r}")
            if j == i + 1:
                raise EditError(f"entry {tok!r} has no value")
            v0, v1 = toks[i + 1][2], toks[j - 1][3]
            rest = text[v1 : toks[j][2]]
            return text[:v0] + new + rest + text[toks[j][2] :]
        i = j + 1
    raise EditError(f"no entry {'/'.join(keys)!r}")
