#!/usr/bin/env python3
"""Regenerate the per-version OpenFOAM catalogues (lptfoam/foam/catalogues) from real source trees.

Why: lptfoam writes dictionaries for several OpenFOAM versions of two forks, and which sub-model
type names exist, and which keywords each type reads without a default, differ between them.
Only Debian's v1912 can run on the development machines, so the facts for every other version
are read from that version's own source: the selection macros (``makeXxxModelType``,
``addToRunTimeSelectionTable``), the ``TypeName`` of each class, the enumerations of names, and
the dictionary reads in each class and its base classes.

Two files per version, in ``lptfoam/foam/catalogues/`` (package data: the case writer and
``lptfoam models`` read them):

* ``openfoam-<version>-types.json``: family -> sorted type names (the format of the v1912 file,
  which was first made by running v1912's solvers with bogus type names);
* ``openfoam-<version>-keywords.json``: where the tree came from (repository, tag, commit) and,
  per family and type, the keywords read without a default (``required``), read without a
  default only on some code path (``conditional``), and read with a default (``optional``).

Usage::

    scripts/openfoam_catalogue.py v2312 --git-dir DIR [--ref OpenFOAM-v2312]
    scripts/openfoam_catalogue.py v1912 --tree /path/to/OpenFOAM-v1912
    scripts/openfoam_catalogue.py --all --mirror /work/.mirror     # every version in VERSIONS

The keyword reading is a lexical scan, not a C++ parser: a read inside an if/else/switch/loop
branch, a ternary, or after an early return counts as conditional; a read in a base class counts
for every type derived from it. It errs towards "conditional", never towards "required".
"""

from __future__ import annotations

import argparse
import bisect
import functools
import io
import json
import os
import re
import subprocess
import sys
import tarfile
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # lptfoam from this source tree
from lptfoam.foam import versions as _lptfoam_versions  # noqa: E402

# ---------------------------------------------------------------------------- versions


@dataclass(frozen=True)
class VersionSource:
    """Where one supported version's source comes from."""

    version: str  # lptfoam's name: "v2312", "foundation-12"
    fork: str  # "ESI" or "Foundation"
    repository: str  # GitHub owner/name
    ref: str  # the tag read


#: the supported versions and their tags are lptfoam's own list (lptfoam/foam/versions.py)
VERSIONS: tuple[VersionSource, ...] = tuple(
    VersionSource(v.name, v.fork, v.repository, v.ref) for v in _lptfoam_versions.VERSIONS
)

# ---------------------------------------------------------------------------- source trees


class SourceTree:
    """Read-only access to one version's files (paths relative to the tree's root)."""

    def paths(self) -> list[str]:
        raise NotImplementedError

    def read(self, path: str) -> str:
        raise NotImplementedError

    def describe(self) -> dict[str, str]:
        raise NotImplementedError

    def prefetch(self, roots: tuple[str, ...]) -> None:
        """Read every file under ``roots`` at once, where that is faster than one by one."""

    def close(self) -> None:
        """Release what reading needed (a helper process)."""

    def under(self, *roots: str, suffixes: tuple[str, ...] = (".H", ".C")) -> list[str]:
        prefixes = tuple(r.rstrip("/") + "/" for r in roots)
        return [p for p in self.paths() if p.startswith(prefixes) and p.endswith(suffixes)]

    def code(self, path: str) -> Code:
        """The file as a :class:`Code`, made once."""
        if not hasattr(self, "_codes"):
            self._codes: dict[str, Code] = {}
        if path not in self._codes:
            self._codes[path] = Code.of(path, self.read(path))
        return self._codes[path]

    def folder(self, path: str) -> list[str]:
        """The files directly in ``path``'s folder."""
        if not hasattr(self, "_folders"):
            self._folders: dict[str, list[str]] = defaultdict(list)
            for p in self.paths():
                self._folders[os.path.dirname(p)].append(p)
        return self._folders[os.path.dirname(path)]


class GitTree(SourceTree):
    """A git directory at one ref, read through a single ``git cat-file --batch`` process."""

    def __init__(self, git_dir: Path, ref: str) -> None:
        self.git_dir, self.ref = Path(git_dir), ref
        self.commit = self._git("rev-parse", f"{ref}^{{commit}}").strip()
        self._paths: list[str] | None = None
        self._cache: dict[str, str] = {}
        self._batch: subprocess.Popen[bytes] | None = None

    def _git(self, *args: str) -> str:
        cmd = ["git", f"--git-dir={self.git_dir}", *args]
        return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout

    def paths(self) -> list[str]:
        if self._paths is None:
            self._paths = self._git("ls-tree", "-r", "--name-only", self.commit).splitlines()
        return self._paths

    def read(self, path: str) -> str:
        if path not in self._cache:
            if self._batch is None:
                cmd = ["git", f"--git-dir={self.git_dir}", "cat-file", "--batch"]
                self._batch = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE)
            assert self._batch.stdin and self._batch.stdout
            self._batch.stdin.write(f"{self.commit}:{path}\n".encode())
            self._batch.stdin.flush()
            header = self._batch.stdout.readline().split()
            if header[-1] == b"missing":
                raise FileNotFoundError(path)
            data = self._batch.stdout.read(int(header[2]) + 1)[:-1]
            self._cache[path] = data.decode("utf-8", errors="replace")
        return self._cache[path]

    def describe(self) -> dict[str, str]:
        return {"tag": self.ref, "commit": self.commit}

    def close(self) -> None:
        """End the ``git cat-file`` process, if one was started."""
        if self._batch is not None:
            assert self._batch.stdin
            self._batch.stdin.close()
            self._batch.wait()
            self._batch = None

    def prefetch(self, roots: tuple[str, ...]) -> None:
        present = [r for r in roots if any(p.startswith(r + "/") for p in self.paths())]
        if not present:
            return
        cmd = ["git", f"--git-dir={self.git_dir}", "archive", self.commit, *present]
        proc = subprocess.run(cmd, capture_output=True)
        if proc.returncode != 0:
            return  # a snapshot missing some large file: read file by file instead
        with tarfile.open(fileobj=io.BytesIO(proc.stdout)) as tar:
            for member in tar:
                f = tar.extractfile(member) if member.isfile() else None
                if f is not None:
                    self._cache[member.name] = f.read().decode("utf-8", errors="replace")


class FolderTree(SourceTree):
    """A plain source folder (an unpacked release tarball, a work tree)."""

    def __init__(self, root: Path) -> None:
        self.root = Path(root)
        self._paths = sorted(
            str(Path(d, f).relative_to(self.root))
            for d, _, files in os.walk(self.root)
            for f in files
        )

    def paths(self) -> list[str]:
        return self._paths

    def read(self, path: str) -> str:
        return (self.root / path).read_text(errors="replace")

    def describe(self) -> dict[str, str]:
        return {"folder": str(self.root)}


# ---------------------------------------------------------------------------- C++ text

_TOKENS = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])+\'', re.S)


@dataclass
class Code:
    """One source file twice, same length: comments blanked, and comments plus strings blanked.

    Patterns match on ``text`` (string literals kept); braces, parentheses and keywords are
    counted on ``masked`` so that a brace inside a string or comment does not count.
    """

    path: str
    text: str
    masked: str

    @functools.cached_property
    def blocks(self) -> list[tuple[int, int]]:
        """(open, close) offsets of every brace pair, by opening offset."""
        out, stack = [], []
        for i, c in enumerate(self.masked):
            if c == "{":
                stack.append(i)
            elif c == "}" and stack:
                out.append((stack.pop(), i))
        out.append((-1, len(self.masked)))  # unmatched braces end nowhere
        return sorted(out)

    def enclosing(self, pos: int) -> list[int]:
        """Opening offsets of the blocks around ``pos``, innermost first."""
        upto = bisect.bisect_left(self.blocks, (pos, -1))
        return [o for o, c in reversed(self.blocks[:upto]) if c > pos and o >= 0]

    @functools.cached_property
    def definitions(self) -> list[tuple[int, str, str, int]]:
        """(offset, class, function, number of parameters) of every member definition."""
        out = []
        for d in _DEFINITION.finditer(self.masked):
            paren = self.masked.find("(", d.end("fn"))
            out.append((d.start(), d.group("cls"), d.group("fn"), arity(self.masked, paren)))
        return out

    @classmethod
    def of(cls, path: str, raw: str) -> Code:
        text, masked = [], []
        last = 0
        for m in _TOKENS.finditer(raw):
            text.append(raw[last : m.start()])
            masked.append(raw[last : m.start()])
            tok = m.group()
            blank = re.sub(r"[^\n]", " ", tok)
            if tok[0] in "\"'":
                text.append(tok)
                masked.append(tok[0] + blank[1:-1] + tok[-1])
            else:
                text.append(blank)
                masked.append(blank)
            last = m.end()
        text.append(raw[last:])
        masked.append(raw[last:])
        return cls(path, "".join(text), "".join(masked))


def matching(masked: str, start: int, open_: str = "(", close: str = ")") -> int:
    """Index just past the bracket that closes the one at ``start``."""
    depth = 0
    for i in range(start, len(masked)):
        if masked[i] == open_:
            depth += 1
        elif masked[i] == close:
            depth -= 1
            if depth == 0:
                return i + 1
    return len(masked)


def arity(masked: str, paren: int) -> int:
    """The number of top-level, comma-separated items in the parentheses opened at ``paren``."""
    if paren < 0:
        return 0
    inner = masked[paren + 1 : matching(masked, paren) - 1]
    if not inner.strip():
        return 0
    depth, n = 0, 1
    for c in inner:
        if c in "(<[{":
            depth += 1
        elif c in ")>]}":
            depth -= 1
        elif c == "," and depth == 0:
            n += 1
    return n


def literals(text: str) -> list[str]:
    return re.findall(r'"((?:\\.|[^"\\])*)"', text)


# ---------------------------------------------------------------------------- classes


@dataclass
class ClassInfo:
    """A class declared in a header: its type name (``TypeName("...")``) and base classes."""

    name: str
    header: str
    type_name: str | None
    bases: list[str]


_CLASS = re.compile(r"\bclass\s+(\w+)\s*(?::(?P<bases>[^;{}]*?))?\{")
_TYPENAME = re.compile(r'\b(?:TypeName|ClassName)(?:NoDebug)?\s*\(\s*"([^"]+)"\s*\)')
#: constraint patch fields take their patch's name: TypeName(emptyFvPatch::typeName_())
_PATCH_TYPENAME = re.compile(r"\bTypeName\s*\(\s*(\w+?)(?:Fv|Poly)Patch::typeName_\(\)\s*\)")


def _base_names(bases: str) -> list[str]:
    """``public A<B>, public ns::C`` -> ['A', 'C']."""
    out, depth, cur = [], 0, ""
    for ch in bases + ",":
        if ch == "<":
            depth += 1
        elif ch == ">":
            depth -= 1
        elif ch == "," and depth == 0:
            name = re.sub(r"<.*", "", cur, flags=re.S)
            words = re.findall(r"\w+", name)
            words = [w for w in words if w not in ("public", "protected", "private", "virtual")]
            if words:
                out.append(words[-1])
            cur = ""
            continue
        cur += ch
    return out


class ClassIndex:
    """Every class declared in the headers under some roots, by name."""

    def __init__(self, tree: SourceTree, roots: tuple[str, ...]) -> None:
        self.tree = tree
        self.by_name: dict[str, list[ClassInfo]] = defaultdict(list)
        self._type_names: dict[str, str] | None = None
        self._reads: dict[str, list[Read]] = {}
        self.class_reads: dict[tuple[str, str], ClassReads] = {}
        for path in tree.under(*roots, suffixes=(".H",)):
            code = tree.code(path)
            for m in _CLASS.finditer(code.masked):
                end = matching(code.masked, m.end() - 1, "{", "}")
                body = code.text[m.end() : end]
                tn = _TYPENAME.search(body) or _PATCH_TYPENAME.search(body)
                info = ClassInfo(
                    m.group(1), path, tn.group(1) if tn else None,
                    _base_names(m.group("bases") or ""),
                )  # fmt: skip
                self.by_name[info.name].append(info)

    def type_names(self) -> dict[str, str]:
        """class -> TypeName, for classes with one unambiguous name."""
        if self._type_names is None:
            self._type_names = {}
            for name, infos in self.by_name.items():
                tns = {i.type_name for i in infos if i.type_name}
                if len(tns) == 1:
                    self._type_names[name] = tns.pop()
        return self._type_names

    def reads(self, path: str) -> list[Read]:
        """The keyword reads of one file, found once."""
        if path not in self._reads:
            self._reads[path] = reads_in(self.tree.code(path), self.type_names())
        return self._reads[path]

    def find(self, name: str, near: str = "") -> ClassInfo | None:
        """The class ``name``; among several, the one declared nearest ``near`` (a path)."""
        cands = self.by_name.get(name, [])
        if not cands:
            return None

        def score(c: ClassInfo) -> tuple[int, int]:
            common = len(os.path.commonprefix([c.header, near]))
            return (c.type_name is not None, common)

        return max(cands, key=score)

    def files_of(self, info: ClassInfo) -> list[str]:
        """The header and its siblings named after it (X.C, XI.H, XIO.C, XNew.C, ...)."""
        stem = os.path.basename(info.header)[:-2]
        return sorted(
            p
            for p in self.tree.folder(info.header)
            if os.path.basename(p).startswith(stem) and p.endswith((".H", ".C"))
        )

    def lineage(self, info: ClassInfo) -> list[tuple[ClassInfo, ClassInfo | None]]:
        """(class, the class derived from it) for the class and its bases, nearest first."""
        out: list[tuple[ClassInfo, ClassInfo | None]] = []
        todo: list[tuple[ClassInfo, ClassInfo | None]] = [(info, None)]
        seen = set()
        while todo:
            c, child = todo.pop(0)
            if c.header + c.name in seen:
                continue
            seen.add(c.header + c.name)
            out.append((c, child))
            for b in c.bases:
                found = self.find(b, near=c.header)
                if found is not None:
                    todo.append((found, c))
        return out

    def dictionary_members(self, info: ClassInfo) -> list[ClassInfo]:
        """Classes of the members that ``info`` constructs from its dictionary.

        ``patchData_(cloud.mesh(), this->coeffDict())`` with ``patchInteractionDataList
        patchData_;`` declared: localInteraction's ``patches`` list is read by that class.
        """
        decl = re.compile(
            r"^[ \t]*(?:const[ \t]+)?(\w+)(?:<[^;{}()\n]*>)?[ \t]+(\w+_)[ \t]*;", re.M
        )
        header = self.tree.code(info.header).masked
        members = {m.group(2): m.group(1) for m in decl.finditer(header)}
        out = []
        for path in self.files_of(info):
            code = self.tree.code(path)
            for name, cls in members.items():
                for m in re.finditer(rf"\b{name}\s*\(", code.masked):
                    args = code.masked[m.end() : matching(code.masked, m.end() - 1) - 1]
                    if re.search(r"\b(coeffDict\(\)|dict)\s*$", args):
                        found = self.find(cls, near=info.header)
                        if found is not None and found not in out and found is not info:
                            out.append(found)
        return out

    def base_calls(self, base: str, child: ClassInfo) -> set[int]:
        """Argument counts of the calls of ``base``'s constructor in ``child``'s files."""
        call = re.compile(rf"[:,]\s*(?:Foam::)?{re.escape(base)}\s*(?:<[^;(){{}}]*>)?\s*\(")
        out = set()
        for path in self.files_of(child):
            code = self.tree.code(path)
            out |= {arity(code.masked, m.end() - 1) for m in call.finditer(code.masked)}
        return out


# ---------------------------------------------------------------------------- keyword reads

#: dictionary methods that fail when the key is missing
REQUIRED_READS = frozenset({
    "lookup", "get", "getWord", "getLabel", "getScalar", "getBool", "getCheck", "getCompat",
    "readEntry", "readCompat", "readCheck", "subDict", "lookupEntry", "lookupEntryCompat",
    "getEntry", "lookupBackwardsCompatible", "lookupCompat",
})  # fmt: skip
#: dictionary methods that take a default, or only test for the key
OPTIONAL_READS = frozenset({
    "lookupOrDefault", "getOrDefault", "readIfPresent", "found", "isDict", "optionalSubDict",
    "subOrEmptyDict", "lookupOrAddDefault", "getOrAdd", "getCheckOrDefault",
    "lookupOrDefaultCompat", "getOrDefaultCompat", "readIfPresentCompat", "readCheckIfPresent",
    "findEntry", "findDict", "subDictOrAdd", "lookupOrDefaultBackwardsCompatible", "foundCompat",
    "lookupEntryPtr", "subDictPtr", "findCompat", "getOrAddCompat",
})  # fmt: skip

_KEY = r'(?:"(?P<key>[\w.:]+)"|(?P<cls>\w+)::typeName\b)'
_TARGS = r"(?:<[^;(){}\"<>]*(?:<[^;(){}\"<>]*>[^;(){}\"<>]*)*>)?"
#: ``.method<T>("key"`` or ``.method(Class::typeName``
_METHOD_READ = re.compile(
    r"\.\s*(?:template\s+)?(?P<method>\w+)\s*" + _TARGS + r"\s*\(\s*\{?\s*" + _KEY
)
_RECEIVER = re.compile(r"(\w+)\s*(?:\(\s*\))?\s*$")
#: Function1 / TimeFunction1 / PatchFunction1 constructors read their own keyword
_FUNCTION1 = re.compile(
    r"\b(?:Function1|TimeFunction1|PatchFunction1)\s*" + _TARGS + r"\s*"
    r"(?:::\s*(?P<fn>New\w*)\s*)?" + _TARGS + r"\s*\("
)
#: a TimeFunction1 member named at construction, ``Cd_(owner.db().time(), "Cd")``, that reads
#: its keyword when ``Cd_.reset(dict)`` is called
_NAMED_MEMBER = re.compile(
    r'\b(?P<member>\w+_)\s*\(\s*[\w.>()-]*time\(\)\s*,\s*"(?P<key>\w+)"\s*\)'
)
#: a demand-driven entry member ``rho0_(dict_, "rho0"[, default])``
_DEMAND = re.compile(r'\b\w+_\s*\(\s*(?:this->)?dict_\s*,\s*"(?P<key>\w+)"\s*(?P<more>,)?')
_CONTROL = re.compile(r"\b(if|for|while|switch|catch|forAll\w*)\s*$")
#: conditions that hold in every case lptfoam writes (``solution { active true; transient yes; }``)
_ASSUMED_TRUE = re.compile(
    r"\s*(?:this->)?(?:owner(?:\(\))?\s*(?:\.|->)\s*)?solution\(\)\s*\.\s*(?:active|transient)\(\)\s*"
)
#: a member function definition as OpenFOAM writes it: ``Foam::Class<T>::name(`` at line start
_DEFINITION = re.compile(
    r"^(?:inline\s+)?[A-Za-z_][^;{}()\n]*?(?P<cls>\w+)\s*(?:<[^;{}()\n]*>)?\s*::\s*"
    r"(?P<fn>~?\w+)\s*(?:\(|$)",
    re.M,
)


def _brace_is_control(masked: str, brace: int) -> bool | None:
    """True for an if/else/loop/switch/case block, False for a function body, None otherwise."""
    before = masked[:brace].rstrip()
    if re.search(r"\b(else|do|try)$", before) or re.search(r"\bcase\b[^;{}]*:$", before):
        return True
    if re.search(r"\bdefault\s*:$", before):
        return True
    if before.endswith(")"):
        depth, i = 0, len(before) - 1
        while i >= 0:
            if before[i] == ")":
                depth += 1
            elif before[i] == "(":
                depth -= 1
                if depth == 0:
                    break
            i -= 1
        if _ASSUMED_TRUE.fullmatch(before[i + 1 : -1]) and re.search(r"\bif\s*$", before[:i]):
            return None  # lptfoam's clouds are always active and transient
        return bool(_CONTROL.search(before[:i]))
    if re.search(r"\b(const|noexcept|override)$", before):
        return False
    return None


def _conditional(code: Code, pos: int) -> bool:
    """Whether the code at ``pos`` runs only on some path through its function (lexically)."""
    m = code.masked
    # a ternary in the same expression
    depth, i = 0, pos - 1
    while i >= 0:
        c = m[i]
        if c in ")]":
            depth += 1
        elif c in "([":
            depth -= 1
        elif c in ";{}" or (c == "," and depth < 0):
            break
        elif c == "?" and depth <= 0:
            return True
        i -= 1
    statement_start = i
    for brace in code.enclosing(pos):
        kind = _brace_is_control(m, brace)
        if kind:
            return True
        if kind is False:
            # an early return earlier in the same function body
            return re.search(r"\breturn\b", m[brace : statement_start + 1]) is not None
    return False


def _function_at(code: Code, pos: int) -> tuple[str | None, int | None]:
    """(member function, None) or (None, constructor's parameter count) that ``pos`` is in.

    (None, None) where it cannot be told (inline code in a class body).
    """
    i = bisect.bisect_left(code.definitions, (pos, "", "", 0))
    if i == 0:
        return None, None
    _, cls, fn, n = code.definitions[i - 1]
    return (None, n) if fn in (cls, "~" + cls) else (fn, None)


@dataclass(frozen=True)
class Read:
    """One keyword read: with a default or not, on some code path only, and where.

    ``function`` names the member function it is in; ``constructor`` is the parameter count
    of the constructor it is in (which overload a derived class calls decides whether it runs).
    """

    key: str
    default: bool
    conditional: bool
    function: str | None
    constructor: int | None


@dataclass
class Keywords:
    """The keywords one type reads, by how it reads them."""

    required: set[str] = field(default_factory=set)
    conditional: set[str] = field(default_factory=set)
    optional: set[str] = field(default_factory=set)

    def add(self, key: str, *, default: bool, conditional: bool) -> None:
        if default:
            self.optional.add(key)
        elif conditional:
            self.conditional.add(key)
        else:
            self.required.add(key)

    def update(self, other: Keywords) -> None:
        self.required |= other.required
        self.conditional |= other.conditional
        self.optional |= other.optional

    def as_json(self) -> dict[str, list[str]]:
        req = self.required
        cond = self.conditional - req
        opt = self.optional - req - cond
        return {"required": sorted(req), "conditional": sorted(cond), "optional": sorted(opt)}


TypeNames = dict[str, str]  # class -> TypeName, to resolve ``Class::typeName`` keys


def reads_in(code: Code, type_names: TypeNames) -> list[Read]:
    """Every keyword a source file reads from a dictionary."""
    out = []

    def add(key: str | None, default: bool, pos: int) -> None:
        if key:
            out.append(Read(key, default, _conditional(code, pos), *_function_at(code, pos)))

    for m in _METHOD_READ.finditer(code.text):
        method = m.group("method")
        recv = _RECEIVER.search(code.text, max(0, m.start() - 40), m.start())
        if recv is not None and recv.group(1) == "args":
            continue  # the command line, not a dictionary
        if method in REQUIRED_READS or method in OPTIONAL_READS:
            key = m.group("key") or type_names.get(m.group("cls") or "")
            add(key, method in OPTIONAL_READS, m.start("method"))
            if "Compat" in method or "BackwardsCompatible" in method:
                # older names still accepted: {{"d", 2112}} / {"new", "old"}
                paren = code.masked.index("(", m.start("method"))
                args = code.text[paren : matching(code.masked, paren)]
                braces = "".join(re.findall(r"\{[^{}]*\}", args))
                for old in literals(braces):
                    if old != key and re.fullmatch(r"\w+", old):
                        add(old, True, m.start("method"))
    for m in _FUNCTION1.finditer(code.masked):
        end = matching(code.masked, m.end() - 1)
        keys = literals(code.text[m.end() : end])
        if keys and re.fullmatch(r"\w+", keys[0]):
            add(keys[0], "IfPresent" in (m.group("fn") or ""), m.start())
    for m in _DEMAND.finditer(code.text):
        add(m.group("key"), bool(m.group("more")), m.start())
    for m in _NAMED_MEMBER.finditer(code.text):
        key = m.group("key")
        for r in re.finditer(rf"\b{m.group('member')}\s*\.\s*reset\s*\(", code.masked):
            add(key, False, r.start())
    return out


def _call_status(codes: list[Code], function: str) -> str:
    """How ``function`` is called in these files: 'never', 'conditionally' or 'always'."""
    call = re.compile(rf"(?<![\w:~]){re.escape(function)}\s*\(")
    sites = [
        (c, m.start())
        for c in codes
        for m in call.finditer(c.masked)
        if not _declaration(c.masked, m.start())
    ]
    if not sites:
        return "never"
    return "conditionally" if all(_conditional(c, pos) for c, pos in sites) else "always"


def _declaration(masked: str, pos: int) -> bool:
    """Whether the name at ``pos`` is declared (``void f(``, ``const T& f(``), not called."""
    prev = re.search(r"(\w+|\S)\s*$", masked[max(0, pos - 80) : pos])
    if prev is None:
        return False
    tok = prev.group(1)
    if tok in (">", "&", "*"):
        return True
    return bool(re.fullmatch(r"\w+", tok)) and tok not in ("return", "else", "case", "do")


@dataclass
class ClassReads:
    """What a type reads (its class and bases), what its selector reads, and the files read."""

    own: Keywords
    selector: Keywords
    files: list[str]


def class_keywords(index: ClassIndex, info: ClassInfo) -> ClassReads:
    """:func:`_class_keywords`, once per class (the MPPIC and colliding clouds share types)."""
    key = (info.header, info.name)
    if key not in index.class_reads:
        index.class_reads[key] = _class_keywords(index, info)
    return index.class_reads[key]


def _class_keywords(index: ClassIndex, info: ClassInfo) -> ClassReads:
    """The keywords a class and its bases read; ``XxxNew.C`` selectors are kept apart.

    A read inside a member function that is only ever called on a conditional path (in the
    same class family), or in a base-class function the family never calls, counts as
    conditional too; a read in a base class constructor counts
    only if the derived class calls that constructor (told by the number of arguments).
    """
    files: list[str] = []
    owner: dict[str, tuple[ClassInfo, ClassInfo | None]] = {}
    for c, child in index.lineage(info):
        for p in index.files_of(c):
            if p not in files:
                files.append(p)
                owner[p] = (c, child)
    for member in index.dictionary_members(info):
        for p in index.files_of(member):
            if p not in files:
                files.append(p)
                owner[p] = (member, None)
    codes = [index.tree.code(p) for p in files]
    status = functools.cache(lambda function: _call_status(codes, function))
    own, selector = Keywords(), Keywords()
    for code in codes:
        target = selector if code.path.endswith("New.C") else own
        cls, child = owner[code.path]
        called = index.base_calls(cls.name, child) if child is not None else None
        for r in index.reads(code.path):
            if called and r.constructor is not None and r.constructor not in called:
                continue  # a constructor overload the derived class does not call
            cond = r.conditional
            if r.function is not None:
                # a member function the class family calls only conditionally, or never (a
                # helper of a base, or an interface function such as general::readDict that
                # construction does not use), reads only on some path at best
                cond |= status(r.function) != "always"
            target.add(r.key, default=r.default, conditional=cond)
    return ClassReads(own, selector, files)


# ---------------------------------------------------------------------------- the catalogue


#: the leaf selection macros of the kinematic clouds -> lptfoam family
LEAF_MACROS = {
    "makeParticleForceModelType": "forces",
    "makeInjectionModelType": "injection",
    "makeDispersionModelType": "dispersion",
    "makePatchInteractionModelType": "patchInteraction",
    "makeStochasticCollisionModelType": "stochasticCollision",
    "makeSurfaceFilmModelType": "surfaceFilm",
    "makeCloudFunctionObjectType": "cloudFunction",
    "makeCollisionModelType": "collision",
    "makePairModelType": "pairModel",
    "makeWallModelType": "wallModel",
    "makePackingModelType": "packing",
    "makePackingModelTypeMPPIC": "packing",
    "makeDampingModelType": "damping",
    "makeDampingModelTypeMPPIC": "damping",
    "makeIsotropyModelType": "isotropy",
    "makeIsotropyModelTypeMPPIC": "isotropy",
    "makeHeatTransferModelType": "heatTransfer",
}
#: the cloud classes the MPPIC and colliding (DPM, uncoupled) solvers instantiate
CLOUDS = {
    "ESI": ("basicKinematicMPPICCloud", "basicKinematicCollidingCloud"),
    "Foundation": ("mppicCloud", "collidingCloud"),
}
#: families selected through a run-time selection table: base class, folders searched
RTS_FAMILIES: dict[str, tuple[str, tuple[str, ...]]] = {
    "particleStress": ("ParticleStressModel", ("src/lagrangian",)),
    "timeScale": ("TimeScaleModel", ("src/lagrangian",)),
    "correctionLimiting": ("CorrectionLimitingMethod", ("src/lagrangian",)),
    "integration": ("integrationScheme", ("src/lagrangian",)),
    # ESI and Foundation <= 10: distributionModel; Foundation 11+: src/OpenFOAM/distributions
    "sizeDistribution": ("distributionModel|distribution",
                         ("src/lagrangian/distributionModels", "src/OpenFOAM/distributions")),
    "decomposition": ("decompositionMethod", ("src/parallel/decompose",)),
    # ESI: transportModel in transportProperties; Foundation 10+: physicalProperties viscosityModel
    "transportModel": ("viscosityModel", ("src/transportModels", "src/physicalProperties")),
    # Foundation 9+: the top-level ``type`` of constant/cloudProperties
    "cloudType": ("parcelCloud", ("src/lagrangian/parcel/clouds",)),
}  # fmt: skip
#: libraries a serial set-up cannot load (decomposePar never offers ptscotch)
RTS_SKIP = ("ptscotchDecomp",)
#: where the phase-incompressible (carrier) turbulence models of the particle solvers are made
TURBULENCE_FILES = (
    "applications/solvers/lagrangian/DPMFoam/DPMTurbulenceModels",  # ESI
    "src/MomentumTransportModels/phaseIncompressible",  # Foundation
)
#: the lagrangian solvers, as lptfoam names them -> their source folder
SOLVERS = {
    "DPMFoam": ("applications/solvers/lagrangian/DPMFoam",),
    "MPPICFoam": ("applications/solvers/lagrangian/DPMFoam/MPPICFoam",
                  "applications/solvers/lagrangian/DPMFoam"),
    "icoUncoupledKinematicParcelFoam":
        ("applications/solvers/lagrangian/icoUncoupledKinematicParcelFoam",),
    "kinematicParcelFoam": ("applications/solvers/lagrangian/kinematicParcelFoam",),
    "denseParticleFoam": ("applications/solvers/lagrangian/denseParticleFoam",),
    "particleFoam": ("applications/solvers/lagrangian/particleFoam",),
    "incompressibleDenseParticleFluid": ("applications/modules/incompressibleDenseParticleFluid",),
    "incompressibleFluid": ("applications/modules/incompressibleFluid",),
    "functions": ("applications/modules/functions",),
}  # fmt: skip


@dataclass
class Catalogue:
    """One version's catalogue: type names per family, keywords per type, selector keywords."""

    types: dict[str, set[str]] = field(default_factory=lambda: defaultdict(set))
    keywords: dict[str, dict[str, Keywords]] = field(default_factory=lambda: defaultdict(dict))
    sources: dict[str, dict[str, list[str]]] = field(default_factory=lambda: defaultdict(dict))
    selectors: dict[str, Keywords] = field(default_factory=lambda: defaultdict(Keywords))

    def add(self, family: str, name: str, reads: ClassReads | None = None) -> None:
        self.types[family].add(name)
        if reads is not None:
            self.keywords[family].setdefault(name, Keywords()).update(reads.own)
            self.selectors[family].update(reads.selector)
            have = self.sources[family].setdefault(name, [])
            have += [f for f in reads.files if f not in have]


def fork_of(tree: SourceTree) -> str:
    if any(p.startswith("src/lagrangian/intermediate/") for p in tree.paths()):
        return "ESI"
    if any(p.startswith("src/lagrangian/parcel/") for p in tree.paths()):
        return "Foundation"
    raise SystemExit("not an OpenFOAM source tree: no src/lagrangian/intermediate or parcel")


_DEFINE = re.compile(r"#define\s+(\w+)\(([^)]*)\)((?:[^\n]*\\\n)*[^\n]*)")
_INCLUDE = re.compile(r'#include\s+"([^"]+)"')


@dataclass
class Macro:
    header: str
    params: list[str]
    body: str


def macros(tree: SourceTree, roots: tuple[str, ...]) -> dict[str, list[Macro]]:
    """name -> every definition of a function-like macro in the headers under ``roots``.

    One name can have several definitions (ESI's makeParcelSurfaceFilmModels is defined for
    kinematic and for thermo clouds); the file's ``#include`` lines decide which one applies.
    """
    out: dict[str, list[Macro]] = defaultdict(list)
    for path in tree.under(*roots, suffixes=(".H",)):
        for m in _DEFINE.finditer(tree.code(path).text):
            params = [a.strip() for a in m.group(2).split(",")]
            out[m.group(1)].append(Macro(path, params, m.group(3).replace("\\\n", "\n")))
    return out


def _pick(defs: list[Macro], text: str) -> Macro:
    """The definition whose header the including text names, else the first."""
    included = {os.path.basename(i) for i in _INCLUDE.findall(text)}
    for d in defs:
        if os.path.basename(d.header) in included:
            return d
    return defs[0]


def cloud_submodels(tree: SourceTree, fork: str, index: ClassIndex, cat: Catalogue) -> None:
    """The sub-models the kinematic clouds register, from the macros they invoke."""
    defs = macros(tree, ("src/lagrangian",))
    clouds = "|".join(CLOUDS[fork])
    invoke = re.compile(rf"\b(make\w+)\s*\(\s*(?:{clouds})\s*\)\s*;")
    call = re.compile(r"\b(make\w+)\s*\(([^()]*)\)")
    seen_heat = False

    def expand(macro: Macro, depth: int = 0) -> None:
        nonlocal seen_heat
        for m in call.finditer(macro.body):
            name, args = m.group(1), [a.strip() for a in m.group(2).split(",")]
            if name in LEAF_MACROS:
                family = LEAF_MACROS[name]
                seen_heat |= family == "heatTransfer"
                info = index.find(args[0], near=macro.header)
                if info is None or info.type_name is None:
                    raise SystemExit(f"{macro.header}: no TypeName for {args[0]} ({name})")
                cat.add(family, info.type_name, class_keywords(index, info))
            elif name in defs and depth < 5:
                expand(_pick(defs[name], tree.read(macro.header)), depth + 1)

    for path in tree.under("src/lagrangian", suffixes=(".C",)):
        text = tree.read(path)
        if "make" not in text:
            continue
        for m in invoke.finditer(Code.of(path, text).text):
            if m.group(1) in defs:
                expand(_pick(defs[m.group(1)], text))
    if not seen_heat:
        # kinematic clouds never select a heat transfer model, so any name is accepted
        cat.add("heatTransfer", "*")


def rts_types(tree: SourceTree, base: str, roots: tuple[str, ...]) -> list[tuple[str, str, str]]:
    """(class, type name or '', file) registered in ``base``'s run-time selection tables.

    Foundation 12's parallel-only ``distributor`` table (redistribution while running) is not
    one a case selects a decomposition from.
    """
    add = re.compile(
        rf"\baddToRunTimeSelectionTable\s*\(\s*(?:\w+::)*(?:{base})\s*,\s*(\w+)\s*,\s*(\w+)\s*\)"
    )
    named = re.compile(
        rf"\baddNamedToRunTimeSelectionTable\s*\(\s*(?:\w+::)*(?:{base})\s*,\s*(\w+)\s*,"
        r"\s*(\w+)\s*,\s*(\w+)\s*\)"
    )
    out = []
    for path in tree.under(*roots, suffixes=(".C",)):
        if any(s in path for s in RTS_SKIP) or "ToRunTimeSelectionTable" not in tree.read(path):
            continue
        text = tree.code(path).text
        out += [(m[1], "", path) for m in add.finditer(text) if m[2] != "distributor"]
        out += [(m[1], m[3], path) for m in named.finditer(text) if m[2] != "distributor"]
    return out


def pasted_types(tree: SourceTree, base: str, roots: tuple[str, ...]) -> list[str]:
    """Type names made by macros that paste two arguments into the registered name.

    ESI's and Foundation 9's ``makeArrheniusTypes(Arrhenius, Casson)`` registers
    ``ArrheniusCasson`` through ``addNamedToRunTimeSelectionTable(..., A##B)``.
    """
    pasted = re.compile(
        rf"addNamedToRunTimeSelectionTable\s*\(\s*(?:{base})\s*,[^,]+,\s*\w+\s*,"
        r"\s*(\w+)\s*##\s*(\w+)\s*\)"
    )
    out = []
    for name, defs in macros(tree, roots).items():
        for d in defs:
            m = pasted.search(d.body)
            if m is None or not {m.group(1), m.group(2)} <= set(d.params):
                continue
            i, j = d.params.index(m.group(1)), d.params.index(m.group(2))
            use = re.compile(rf"\b{name}\s*\(([^()]*)\)\s*;")
            for path in tree.under(os.path.dirname(d.header), suffixes=(".C",)):
                for u in use.finditer(tree.code(path).text):
                    args = [a.strip() for a in u.group(1).split(",")]
                    out.append(args[i] + args[j])
    return out


def rts_families(tree: SourceTree, cat: Catalogue) -> None:
    roots = tuple(sorted({r for _, rs in RTS_FAMILIES.values() for r in rs}))
    index = ClassIndex(tree, roots)
    for family, (base, froots) in RTS_FAMILIES.items():
        for cls, named, path in rts_types(tree, base, froots):
            info = index.find(cls, near=path)
            if info is None and named:
                cat.add(family, named)  # a typedef'd template (Foundation's mppicCloud)
                continue
            if info is None:
                raise SystemExit(f"{path}: class {cls} registered in {base} not found")
            name = named or info.type_name or cls
            cat.add(family, name, class_keywords(index, info))
        for name in pasted_types(tree, base, froots):
            cat.add(family, name)


def averaging(tree: SourceTree, index: ClassIndex, cat: Catalogue) -> None:
    """MPPIC averaging methods, registered by explicit template table entries."""
    entry = re.compile(r"ConstructorToTable\s*<\s*(?:Foam::)?AveragingMethods::(\w+)\s*<")
    for path in tree.under("src/lagrangian", suffixes=(".C",)):
        if path.endswith("makeAveragingMethods.C"):
            for cls in sorted(set(entry.findall(tree.code(path).text))):
                info = index.find(cls, near=path)
                if info is None or info.type_name is None:
                    raise SystemExit(f"{path}: no TypeName for averaging method {cls}")
                cat.add("averaging", info.type_name, class_keywords(index, info))


def interpolation(tree: SourceTree, cat: Catalogue) -> None:
    """Interpolation schemes the cloud may name in solution.interpolationSchemes."""
    root = "src/finiteVolume/interpolation/interpolation"
    index = ClassIndex(tree, (root,))
    # makeInterpolation(X); Foundation 11+: FOR_ALL_FIELD_TYPES(makeInterpolation, X);
    make = re.compile(r"\bmakeInterpolation(?:Type)?\s*[(,]\s*(\w+)")
    for path in tree.under(root, suffixes=(".C",)):
        for cls in make.findall(tree.code(path).text):
            info = index.find(cls, near=path)
            if info is not None and info.type_name is not None:
                cat.add("interpolation", info.type_name)


#: the classes that read simulationType and the RAS / LES / laminar sub-dictionary
TURBULENCE_KINDS = {"laminar": "laminarModel", "RAS": "RASModel", "LES": "LESModel"}
TURBULENCE_ROOTS = ("src/TurbulenceModels/turbulenceModels",  # ESI
                    "src/MomentumTransportModels/momentumTransportModels")  # fmt: skip


def turbulence(tree: SourceTree, cat: Catalogue) -> None:
    """Carrier turbulence models of the particle solvers (phase-incompressible), by kind.

    The kinds (``simulationType``) carry the keywords of their sub-dictionary (``RAS { model;
    turbulence; }``) and of the selection (``simulationType``).
    """
    make = re.compile(r"\bmake(Laminar|RAS|LES)Model\s*\(\s*(\w+)\s*\)\s*;")
    index = ClassIndex(tree, TURBULENCE_ROOTS)
    for path in tree.under(*TURBULENCE_FILES, suffixes=(".C",)):
        text = tree.code(path).text
        if re.search(r"\bmakeBase(?:Turbulence|MomentumTransport)Model\s*\(", text):
            for kind, cls in TURBULENCE_KINDS.items():
                info = index.find(cls)
                cat.add("turbulence", kind, None if info is None else class_keywords(index, info))
        for _, model in make.findall(text):
            cat.add("turbulence", model)


#: where the boundary conditions of the fields lptfoam writes in 0/ are made
PATCH_FIELD_ROOTS = (
    "src/finiteVolume/fields/fvPatchFields",
    "src/TurbulenceModels/turbulenceModels/derivedFvPatchFields",  # ESI wall functions
    "src/MomentumTransportModels/momentumTransportModels/derivedFvPatchFields",  # Foundation
)


def patch_fields(tree: SourceTree, cat: Catalogue) -> None:
    """Boundary condition types (``0/<field> boundaryField { <patch> { type X; } }``).

    ``makePatchTypeField(fvPatchVectorField, noSlipFvPatchVectorField)`` and its variants name
    the class; ``makePatchFields(inletOutlet)`` the template ``inletOutletFvPatchField``.
    """
    index = ClassIndex(tree, PATCH_FIELD_ROOTS)
    one = re.compile(r"\bmake\w*PatchTypeField\s*\(\s*\w+\s*,\s*(\w+)\s*\)")
    templated = re.compile(r"\bmake(?:Template|NullConstructable)?PatchFields\s*\(\s*(\w+)\s*\)")
    for path in tree.under(*PATCH_FIELD_ROOTS, suffixes=(".C",)):
        text = tree.code(path).text
        classes = one.findall(text) + [f"{n}FvPatchField" for n in templated.findall(text)]
        for cls in classes:
            info = index.find(cls, near=path)
            if info is not None and info.type_name is not None:
                cat.add("patchField", info.type_name)


def _choices(text: str, var: str) -> set[str]:
    """Names a string variable is compared with, or listed in its ``<var>Names`` table."""
    out = set(re.findall(rf'\b{var}\s*==\s*"(\w+)"', text))
    # Foundation: template<> const char* NamedEnum<Foam::x::<var>, N>::names[] = {...};
    named = rf"NamedEnum\s*<[^;]*?\b{var}\s*,\s*\d+\s*>\s*::\s*names\s*\[\s*\]\s*=\s*\{{([^}}]*)\}}"
    for m in re.finditer(named, text):
        out |= set(literals(m.group(1)))
    for m in re.finditer(rf"\b{var}Names_?\s*(?:\(|\{{|=|\n)", text):
        stmt = text[m.start() : text.index(";", m.start())]
        for lit in literals(stmt):
            out |= set(re.findall(r"\w+", lit))
    return out


#: enumerated options: family -> (file name suffix, variable)
CHOICES = {
    "parcelBasis": (("/InjectionModel/InjectionModel.C",), "parcelBasisType"),
    "uniformParcelSize": (("/InjectionModel/injectionModel.C",), "uniformParcelSize"),
    "sourceTerms": (("/cloudSolution/cloudSolution.C",), "scheme"),
    "interactionResult": (("/PatchInteractionModel/PatchInteractionModel.C",), "interactionType"),
    # ESI coneNozzleInjection; Foundation's coneInjection took over its options
    "coneNozzleMethod": (("/ConeNozzleInjection.C", "/ConeInjection/ConeInjection.C"),
                         "injectionMethod"),
    "coneNozzleFlow": (("/ConeNozzleInjection.C", "/ConeInjection/ConeInjection.C"), "flowType"),
}  # fmt: skip


def choices(tree: SourceTree, fork: str, cat: Catalogue) -> None:
    for family, (suffixes, var) in CHOICES.items():
        if family.startswith("cone"):
            # ESI's coneInjection has no such options; Foundation has no coneNozzleInjection
            suffixes = suffixes[:1] if fork == "ESI" else suffixes[1:]
        for path in tree.under("src/lagrangian", suffixes=(".C",)):
            if path.endswith(suffixes):
                for name in _choices(tree.code(path).text, var):
                    cat.add(family, name)


#: cloud-level dictionaries: pseudo-type -> (class, folder it is declared in); ESI's kinematic
#: classes are Foundation's momentum ones. A colliding or MPPIC cloud reads the base entries too.
CLOUD_LEVEL = {
    "solution": ("cloudSolution", "/cloudSolution/"),
    "constantProperties": ("constantProperties", "/(Kinematic|Momentum)Parcel/"),
    "collidingConstantProperties": ("constantProperties", "/CollidingParcel/"),
    "cloud": ("(Kinematic|Momentum)Cloud", "/(Kinematic|Momentum)Cloud/"),
    "collidingCloud": ("CollidingCloud", "/CollidingCloud/"),
    "mppicCloud": ("MPPICCloud", "/MPPICCloud/"),
}


def cloud_level(tree: SourceTree, index: ClassIndex, cat: Catalogue) -> None:
    """Keywords of the cloud dictionary outside the sub-models (solution, constantProperties).

    Only a class's own files count here (not its bases): a colliding cloud's entry lists what
    it adds to the base cloud.
    """
    for name, (cls, folder) in CLOUD_LEVEL.items():
        merged = ClassReads(Keywords(), Keywords(), [])
        for cname, infos in index.by_name.items():
            for info in infos:
                if re.fullmatch(cls, cname) and re.search(folder, info.header):
                    for path in index.files_of(info):
                        if path in merged.files:
                            continue
                        merged.files.append(path)
                        for r in index.reads(path):
                            merged.own.add(r.key, default=r.default,
                                           conditional=r.conditional)  # fmt: skip
        if merged.files:
            cat.add("cloud", name, merged)


def solvers(tree: SourceTree, cat: Catalogue) -> None:
    """The particle solvers present, with the keywords the files of their folders read.

    Only a solver folder's own files count (MPPICFoam's folder is inside DPMFoam's and
    includes DPMFoam's createFields.H, so it reads both).
    """
    for name, folders in SOLVERS.items():
        if not any(p.startswith(folders[0] + "/Make/") for p in tree.paths()):
            continue
        files = [
            p for folder in folders for p in tree.under(folder) if os.path.dirname(p) == folder
        ]
        reads = ClassReads(Keywords(), Keywords(), files)
        for p in files:
            for r in reads_in(tree.code(p), {}):
                reads.own.add(r.key, default=r.default, conditional=r.conditional)
        cat.add("solver", name, reads)


#: every folder the catalogue reads
ROOTS = (
    "src/lagrangian", "src/OpenFOAM/distributions", "src/finiteVolume/interpolation/interpolation",
    *PATCH_FIELD_ROOTS, *TURBULENCE_ROOTS, "src/MomentumTransportModels/phaseIncompressible",
    "src/parallel/decompose", "src/transportModels", "src/physicalProperties",
    "applications/solvers/lagrangian", *TURBULENCE_FILES,
    *(folder for folders in SOLVERS.values() for folder in folders),
)  # fmt: skip


def build(tree: SourceTree) -> tuple[str, Catalogue]:
    """The catalogue of one source tree, and its fork."""
    fork = fork_of(tree)
    tree.prefetch(ROOTS)
    cat = Catalogue()
    index = ClassIndex(tree, ("src/lagrangian",))
    cloud_submodels(tree, fork, index, cat)
    rts_families(tree, cat)
    averaging(tree, index, cat)
    interpolation(tree, cat)
    patch_fields(tree, cat)
    turbulence(tree, cat)
    choices(tree, fork, cat)
    cloud_level(tree, index, cat)
    solvers(tree, cat)
    return fork, cat


#: kept out of the types file, which holds the sub-model families (tests/models/test_coverage
#: wants each of its types catalogued or excluded): cloud-level dictionaries, the solvers and
#: the boundary conditions go to the keywords file
NOT_TYPES = ("cloud", "solver", "patchField")


def write(version: str, fork: str, tree: SourceTree, cat: Catalogue, out: Path,
          repository: str | None) -> list[Path]:  # fmt: skip
    types = {f: sorted(n) for f, n in sorted(cat.types.items()) if f not in NOT_TYPES}
    keywords = {
        "version": version,
        "fork": fork,
        **({"repository": repository} if repository else {}),
        **tree.describe(),
        "generated_by": "scripts/openfoam_catalogue.py",
        "solvers": sorted(cat.types.get("solver", ())),
        "patchFields": sorted(cat.types.get("patchField", ())),
        "selectors": {f: kw.as_json() for f, kw in sorted(cat.selectors.items())},
        "keywords": {
            f: {t: {**kw.as_json(), "sources": cat.sources[f][t]} for t, kw in sorted(by.items())}
            for f, by in sorted(cat.keywords.items())
        },
    }
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"openfoam-{version}-types.json", out / f"openfoam-{version}-keywords.json"]
    paths[0].write_text(json.dumps(types, indent=1) + "\n")
    paths[1].write_text(_compact_lists(json.dumps(keywords, indent=1)) + "\n")
    return paths


def _compact_lists(text: str) -> str:
    """JSON with every list of strings on one line (the keywords file stays readable)."""
    return re.sub(
        r'\[\n\s*((?:"[^"\n]*",\n\s*)*"[^"\n]*")\n\s*\]',
        lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",\n")) + "]",
        text,
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("version", nargs="?", help="v1912 ... v2412, foundation-9 ... foundation-12")
    ap.add_argument("--git-dir", type=Path, help="a git directory holding the version's tag")
    ap.add_argument("--ref", help="the tag or commit (default: the one in VERSIONS)")
    ap.add_argument("--tree", type=Path, help="a plain source folder instead of a git directory")
    ap.add_argument("--all", action="store_true", help="every version in VERSIONS")
    ap.add_argument("--mirror", type=Path, help="folder of <owner>+<name>/repo git directories")
    ap.add_argument("-o", "--out", type=Path, default=_lptfoam_versions.CATALOGUES)
    args = ap.parse_args(argv)

    known = {v.version: v for v in VERSIONS}
    jobs: list[tuple[str, SourceTree, str | None]] = []
    if args.all:
        if args.mirror is None:
            ap.error("--all needs --mirror")
        for v in VERSIONS:
            git_dir = args.mirror / v.repository.replace("/", "+") / "repo"
            jobs.append((v.version, GitTree(git_dir, v.ref), v.repository))
    elif args.version is None:
        ap.error("name a version, or --all")
    elif args.tree is not None:
        jobs.append((args.version, FolderTree(args.tree), None))
    elif args.git_dir is not None:
        ref = args.ref or (known[args.version].ref if args.version in known else None)
        if ref is None:
            ap.error(f"--ref is needed for {args.version}")
        repo = known[args.version].repository if args.version in known else None
        jobs.append((args.version, GitTree(args.git_dir, ref), repo))
    else:
        ap.error("give --git-dir or --tree")
    for version, tree, repo in jobs:
        try:
            fork, cat = build(tree)
        finally:
            tree.close()
        for p in write(version, fork, tree, cat, args.out, repo):
            print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
