"""The plain shell lines of an Allrun lptfoam runs: a few file commands, writing in the case only.

Tutorials prepare files with one-line shell commands (cyclone: ``cp $FOAM_TUTORIALS/...``,
mixerVesselAMI2D: ``m4 system/blockMeshDict.m4 > system/blockMeshDict``). lptfoam runs such a
line with ``sh -c`` in the case folder when it is one command of :data:`COMMANDS`, without
pipes, command lists or command substitution, every variable in it is set, and everything it
writes or removes is inside the case folder (an Allrun is a file lptfoam did not write: it may
be hostile). Any other line is not run, and the reason is kept for the diagnosis.
"""

from __future__ import annotations

import gzip
import os
import re
import shlex
import shutil
from dataclasses import dataclass
from pathlib import Path

from lptfoam.foam.atomic import write_bytes_atomic

__all__ = ["COMMANDS", "ShellStep", "shell_step", "unpack_named"]

#: command -> which of its arguments it writes: "last" (the destination), "all", or "" (none)
COMMANDS = {
    "cp": "last", "mv": "all", "ln": "last", "rm": "all", "mkdir": "all", "touch": "all",
    "sed": "files", "m4": "", "cat": "", "echo": "", "gunzip": "all", "gzip": "all",
}  # fmt: skip
_VAR = re.compile(r"\$(?:\{(\w+)\}|(\w+))")
_OPERATORS = {"|", "||", "&", "&&", ";", ";;", "<", "<<", "(", ")"}
_REDIRECT = {">", ">>"}


@dataclass(frozen=True)
class ShellStep:
    """A shell line lptfoam can run: its name (the command), the paths it reads, and the case
    files it names that exist only gzipped (Debian ships tutorial files so: unpacked first)."""

    name: str
    inputs: tuple[str, ...]
    packed: tuple[str, ...] = ()


def _expand(word: str, env: dict[str, str]) -> str | None:
    """``word`` with ``$VAR`` / ``${VAR}`` replaced from ``env``; None if one is not set."""
    missing = False

    def sub(m: re.Match[str]) -> str:
        nonlocal missing
        value = env.get(m.group(1) or m.group(2))
        missing = missing or value is None
        return value or ""

    out = _VAR.sub(sub, word)
    return None if missing else out


def _inside(path: str, case: Path, *, or_case: bool = True) -> bool:
    """``path`` (links resolved) is in the case folder, or is the folder itself if ``or_case``
    (a destination: ``cp x .``; never for what is removed or moved: ``rm -rf .``)."""
    root = Path(os.path.realpath(case))
    full = Path(os.path.realpath(case / path))
    return (or_case and full == root) or root in full.parents


def shell_step(line: str, case: Path, env: dict[str, str]) -> ShellStep | str:
    """The step of a plain shell line, or why lptfoam does not run it."""
    if "`" in line or "$(" in line or "<(" in line:
        return "command substitution"
    try:
        lexer = shlex.shlex(line, posix=True, punctuation_chars="|&;<>()")
        lexer.whitespace_split = True
        lexer.commenters = "#"
        tokens = list(lexer)
    except ValueError:
        return "unbalanced quotes"
    if not tokens or tokens[0] not in COMMANDS:
        return f"{tokens[0] if tokens else 'empty'}: not one of {', '.join(COMMANDS)}"
    if any(t in _OPERATORS for t in tokens):
        return "more than one command (pipes, lists or input redirection)"
    if shutil.which(tokens[0], path=env.get("PATH")) is None:
        return f"{tokens[0]} is not installed (Debian: apt-get install {tokens[0]})"
    words: list[str] = []
    written: list[str] = []
    i = 1
    while i < len(tokens):
        tok = tokens[i]
        if tok in _REDIRECT:
            if i + 1 >= len(tokens):
                return "a redirection without a file"
            written.append(tokens[i + 1])
            i += 2
            continue
        words.append(tok)
        i += 1
    expanded = [_expand(w, env) for w in [*words, *written]]
    if any(w is None for w in expanded):
        unset = sorted({m[0] or m[1] for w in [*words, *written] for m in _VAR.findall(w)}
                       - set(env))  # fmt: skip
        return f"${', $'.join(unset)} not set"
    args = [w for w in expanded[: len(words)] if w is not None]
    script = ("-e", "-f") if tokens[0] == "sed" else ()  # sed's options that take a script
    files = [a for k, a in enumerate(args)
             if not a.startswith("-") and not (k and args[k - 1] in script)]  # fmt: skip
    written = [w for w in expanded[len(words) :] if w is not None]
    rule = COMMANDS[tokens[0]]
    dest = files[-1:] if rule == "last" else []  # cp/ln's destination: the case folder will do
    if rule == "all" and not (tokens[0] in ("gzip", "gunzip") and "-c" in args):
        written += files
    elif rule == "files":  # sed: the script is the first word unless -e or -f gives it
        files = files if {"-e", "-f"} & set(args) else files[1:]
        written += files if any(a.startswith("-i") for a in args) else []
    elif tokens[0] == "echo":
        files = []  # its words are text, not files
    outside = [w for w in written if not _inside(w, case, or_case=False)]
    outside += [w for w in dest if not _inside(w, case)]
    if outside:
        return f"writes outside the case folder ({', '.join(outside)})"
    packed = tuple(f for f in files if _inside(f, case) and not (case / f).exists()
                   and (case / f"{f}.gz").is_file())  # fmt: skip
    # every path it names, existing or not (the same inputs whatever the state of the case)
    return ShellStep(tokens[0], tuple(dict.fromkeys(files)), packed)


def unpack_named(case: Path, line: str, env: dict[str, str]) -> list[str]:
    """Unpack the case files ``line`` names that exist only gzipped (the ``.gz`` is kept)."""
    step = shell_step(line, case, env)
    if isinstance(step, str):
        return []
    for rel in step.packed:
        with gzip.open(case / f"{rel}.gz", "rb") as src:
            write_bytes_atomic(case / rel, src.read())
    return list(step.packed)
