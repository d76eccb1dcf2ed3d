"""The plain shell lines of an Allrun lptfoam runs: a few file commands, writing in the case only.

Tutorials prepare files with one-line shell commands (cyclone: ``cp $FOAM_TUTORIALS/...``,
mixerVesselAMI2D: ``m4 system/blockMeshDict.m4 > system/blockMeshDict``). An Allrun is a file
lptfoam did not write, so such a line is never handed to a shell. lptfoam splits it into words
itself (:func:`shlex`, POSIX quoting), and runs it only when it is one command of
:data:`COMMANDS` with options lptfoam knows, expands only ``$NAME`` and ``${NAME}`` (every one
set), has no glob, ``~``, pipe, list, substitution or redirection but ``>``/``>>`` to a file,
and everything it writes, removes or links to resolves inside the case folder (links followed).
The command is then executed directly (no shell), checked again at that moment
(``python -m lptfoam.run.shell LINE`` in the case folder), so a link made by an earlier line
cannot carry a later one outside. ``sed`` takes only ``s`` commands without the ``w``/``e``
flags. ``m4`` expands the case's own macro files, and those may run commands (``esyscmd``:
mixerVesselAMI2D computes its vertices with perl so): that is trusted as the case's Allrun is
(docs/security.md); lptfoam checks the m4 line itself. Any other line is not run, and the
reason is kept for the diagnosis.
"""

from __future__ import annotations

import gzip
import os
import re
import shlex
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

from lptfoam.foam.atomic import write_bytes_atomic

__all__ = [
    "COMMANDS",
    "ShellStep",
    "command_for",
    "main",
    "shell_step",
    "unpack_named",
]


@dataclass(frozen=True)
class Command:
    """What a command's operands are (``writes``) and the short options it may take."""

    writes: str  #: "last" (the destination), "all", "none" (read only) or "text" (no paths)
    flags: str  #: the short options lptfoam accepts, each a letter without an argument


COMMANDS: dict[str, Command] = {
    "cp": Command("last", "rRfpavn"), "mv": Command("all", "fnv"),
    "ln": Command("last", "sfnv"), "rm": Command("all", "rRfv"), "mkdir": Command("all", "pv"),
    "touch": Command("all", "c"), "sed": Command("none", "nEr"), "m4": Command("none", ""),
    "cat": Command("none", ""), "echo": Command("text", "ne"),
    "gzip": Command("all", "cdfkqv"), "gunzip": Command("all", "cfkqv"),
}  # fmt: skip
_VAR = re.compile(r"\$(?:\{(\w+)\}|(\w+))")
_PUNCT = "|&;<>()"
_REDIRECT = {">": False, ">>": True}  # -> append
#: one sed substitution with its delimiter, no w/e flags (they write files or run commands)
_PART = r"(?:\\.|(?!(?P=d)).)*"  # a pattern or replacement: escapes, or not the delimiter
_SED_S = re.compile(rf"s(?P<d>[^\w\s\\]){_PART}(?P=d){_PART}(?P=d)[gIip0-9]*")


@dataclass(frozen=True)
class ShellStep:
    """A shell line lptfoam can run: its name (the command), the paths it reads, the case files
    it names that exist only gzipped (Debian ships tutorial files so: unpacked first), and what
    is executed (``argv``, standard output to ``stdout`` in the case, appended if ``append``)."""

    name: str
    inputs: tuple[str, ...]
    packed: tuple[str, ...] = ()
    argv: tuple[str, ...] = ()
    stdout: str | None = None
    append: bool = False


def _expand(word: str, env: dict[str, str]) -> str | None:
    """``word`` with ``$NAME`` / ``${NAME}`` replaced from ``env``; None if one is not set."""
    missing = False

    def sub(m: re.Match[str]) -> str:
        nonlocal missing
        value = env.get(m.group(1) or m.group(2))
        missing = missing or value is None
        return value or ""

    out = _VAR.sub(sub, word)
    return None if missing else out


def _inside(path: str, base: Path, case: Path, *, or_case: bool = True) -> bool:
    """``path`` (relative to ``base``; links resolved) is in the case folder, or is the folder
    itself if ``or_case`` (a destination: ``cp x .``; never for what is removed or moved)."""
    root = Path(os.path.realpath(case))
    full = Path(os.path.realpath(base / path))
    return (or_case and full == root) or root in full.parents


def _words(line: str) -> list[str] | str:
    """The line's words as a POSIX shell splits them (a word starting with ``#`` ends it)."""
    if "`" in line or "$(" in line or "<(" in line:
        return "command substitution"
    try:
        lexer = shlex.shlex(line, posix=True, punctuation_chars=_PUNCT)
        lexer.whitespace_split = True
        lexer.commenters = ""
        tokens = list(lexer)
    except ValueError:
        return "unbalanced quotes"
    for k, tok in enumerate(tokens):
        if tok.startswith("#"):
            return tokens[:k]
    return tokens


def _options(cmd: str, words: list[str]) -> tuple[list[str], list[str], list[str]] | str:
    """(options, operands, sed scripts) of ``words``, or why an option is not accepted."""
    spec = COMMANDS[cmd]
    opts: list[str] = []
    operands: list[str] = []
    scripts: list[str] = []
    only_operands = False
    k = 0
    while k < len(words):
        w = words[k]
        k += 1
        if only_operands or cmd == "echo" or not w.startswith("-") or w == "-":
            operands.append(w)
        elif w == "--":
            only_operands = True
        elif cmd == "sed" and w == "-e" and k < len(words):
            scripts.append(words[k])
            k += 1
        elif cmd == "sed" and w == "-i":
            opts.append(w)
        elif w.startswith("--") or any(c not in spec.flags for c in w[1:]):
            return f"{cmd} option {w} is not one lptfoam runs (it knows -{spec.flags or ' none'})"
        else:
            opts.append(w)
    if cmd == "sed":
        if not scripts and operands:
            scripts.append(operands.pop(0))
        bad = [s for s in scripts if not _SED_S.fullmatch(s)]
        if bad or not scripts:
            return f"sed script {bad[0] if bad else '(none)'}: only s/.../.../ without w or e"
    return opts, operands, scripts


def _link_sources_outside(operands: list[str], symbolic: bool, case: Path) -> list[str]:
    """The ``ln`` targets that resolve outside the case (a later write would follow them)."""
    *sources, dest = operands
    into = case / dest if (case / dest).is_dir() else (case / dest).parent
    out = []
    for src in sources:
        base = into if symbolic and not os.path.isabs(src) else case
        if not _inside(src, base, case, or_case=False):
            out.append(src)
    return out


def shell_step(line: str, case: Path, env: dict[str, str]) -> ShellStep | str:
    """The step of a plain shell line run in ``case``, or why lptfoam does not run it."""
    env = {**env, "PWD": str(case)}  # what the step sees: it runs in the case folder
    tokens = _words(line)
    if isinstance(tokens, str):
        return tokens
    if not tokens or tokens[0] not in COMMANDS:
        return f"{tokens[0] if tokens else 'empty'}: not one of {', '.join(COMMANDS)}"
    cmd = tokens[0]
    words: list[str] = []
    stdout: str | None = None
    append = False
    k = 1
    while k < len(tokens):
        tok = tokens[k]
        if all(c in _PUNCT for c in tok):
            if tok not in _REDIRECT or stdout is not None:
                return f"more than one command or a redirection lptfoam does not run ({tok})"
            if k + 1 >= len(tokens) or all(c in _PUNCT for c in tokens[k + 1]):
                return "a redirection without a file"
            if words and words[-1].isdigit():
                return f"a redirection of file descriptor {words[-1]}"
            stdout, append = tokens[k + 1], _REDIRECT[tok]
            k += 2
            continue
        words.append(tok)
        k += 1
    raw = [*words, *([stdout] if stdout is not None else [])]
    for w in raw:
        if "$" in _VAR.sub("", w):
            return f"{w}: only $NAME and ${{NAME}} are expanded"
    expanded = [_expand(w, env) for w in raw]
    if any(w is None for w in expanded):
        unset = sorted({m[0] or m[1] for w in raw for m in _VAR.findall(w)} - set(env))
        return f"${', $'.join(unset)} not set"
    args = [w for w in expanded if w is not None]
    if stdout is not None:
        stdout = args.pop()
    if cmd != "echo" and any(w.startswith("~") or any(c in w for c in "*?[") for w in args):
        return "globs and ~ are not expanded (name the files)"
    if shutil.which(cmd, path=env.get("PATH")) is None:
        return f"{cmd} is not installed (Debian: apt-get install {cmd})"
    parsed = _options(cmd, args)
    if isinstance(parsed, str):
        return parsed
    opts, operands, _ = parsed
    rule = COMMANDS[cmd].writes
    files = [] if rule == "text" else operands
    written: list[str] = [] if stdout is None else [stdout]
    dest: list[str] = []
    if rule == "last":
        if len(operands) < 2:
            return f"{cmd} needs a source and a destination"
        dest = operands[-1:]
    else:
        to_stdout = cmd in ("gzip", "gunzip") and any("c" in o for o in opts)
        in_place = cmd == "sed" and "-i" in opts
        if (rule == "all" and not to_stdout) or in_place:
            written += operands
    outside = [w for w in written if not _inside(w, case, case, or_case=False)]
    outside += [w for w in dest if not _inside(w, case, case)]
    if cmd == "ln":
        outside += _link_sources_outside(operands, any("s" in o for o in opts), case)
    if outside:
        return f"writes outside the case folder ({', '.join(outside)})"
    argv = [cmd, *args]
    packed = tuple(f for f in files if _inside(f, case, case) and not (case / f).exists()
                   and (case / f"{f}.gz").is_file())  # fmt: skip
    # every path it names, existing or not (the same inputs whatever the state of the case)
    return ShellStep(cmd, tuple(dict.fromkeys(files)), packed, tuple(argv), stdout, append)


#: runs :func:`main` of this very lptfoam (argv: the folder holding the package, the line)
_BOOT = (
    "import sys; sys.path.insert(0, sys.argv[1]); from lptfoam.run.shell import main; "
    "sys.exit(main(sys.argv[2:]))"
)


def command_for(line: str) -> tuple[str, ...]:
    """What the runner executes for a shell line: :func:`main` of this lptfoam (the same
    tree as the runner's, installed or not), which checks the line again and executes it."""
    return (sys.executable, "-c", _BOOT, str(Path(__file__).resolve().parents[2]), line)


def unpack_named(case: Path, line: str, env: dict[str, str]) -> list[str]:
    """Unpack the case files ``line`` names that exist only gzipped (the ``.gz`` is kept)."""
    step = shell_step(line, case, env)
    if isinstance(step, str):
        return []
    for rel in step.packed:
        with gzip.open(case / f"{rel}.gz", "rb") as src:
            write_bytes_atomic(case / rel, src.read())
    return list(step.packed)


def main(argv: list[str] | None = None) -> int:
    """``python -m lptfoam.run.shell LINE``: check LINE in the current folder (the case) as it
    is now, then execute it without a shell; exit 2 with the reason if it cannot run."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m lptfoam.run.shell LINE (in the case folder)", file=sys.stderr)
        return 2
    case = Path.cwd()
    step = shell_step(args[0], case, dict(os.environ))
    if isinstance(step, str):
        print(f"lptfoam: not run: {args[0]} ({step})", file=sys.stderr)
        return 2
    if step.stdout is not None:
        mode = os.O_WRONLY | os.O_CREAT | os.O_NOFOLLOW
        mode |= os.O_APPEND if step.append else os.O_TRUNC
        fd = os.open(case / step.stdout, mode, 0o666)
        os.dup2(fd, 1)
        os.close(fd)
    os.execvp(step.argv[0], list(step.argv))
    return 0  # not reached


if __name__ == "__main__":
    sys.exit(main())
