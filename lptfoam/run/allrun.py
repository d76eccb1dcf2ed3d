"""Which steps a case needs besides the solver: a tutorial-style ``Allrun``, or the defaults.

lptfoam's own cases run their ``Allpre``; anyone's case runs the lines of its ``Allrun`` (or of
the block of its parent folder's ``Allrun`` that ``cd``s into it: a stage of a multi-stage
case) before and after the solver, in their order: ``runApplication`` lines, ``restore0Dir``,
and plain shell lines of a few file commands (``cp``, ``m4``, ``sed``, ...; :mod:`.shell`).
Decomposition and reconstruction are lptfoam's own; a case with a ``blockMeshDict`` and no mesh
gets ``blockMesh``. Lines lptfoam cannot run are kept and named (:attr:`_StepPlan.not_run`).
lptfoam never renumbers a mesh: ``renumberMesh`` is refused for a decomposed case with a cloud.
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass, field
from pathlib import Path

from lptfoam.foam.casedir import PLAN_FILE, list_processor_dirs

from .context import cloud_names
from .errors import RunRefused
from .shell import command_for, shell_step

__all__ = ["PrepStep", "allrun_stages"]


@dataclass(frozen=True)
class PrepStep:
    """One preparation step: its log name, command, kind and the files it reads."""

    name: str  # log.<name>
    command: tuple[str, ...]
    kind: str  # "openfoam" | "shell" | "restore0" | "allpre"
    line: str  # the Allrun line it comes from ("" for a default step)
    inputs: tuple[str, ...] = ()  # paths (relative to the case, or absolute) it depends on


@dataclass
class _StepPlan:
    """The steps besides the solver, and what was noticed reading the case."""

    pre: list[PrepStep]  # before the solver, in the Allrun's order
    post: list[tuple[str, list[str]]]  # after a successful solver run
    notes: list[str]
    not_run: list[str] = field(default_factory=list)  # Allrun lines lptfoam cannot run, and why
    parallel: bool = False  # the Allrun runs the solver with runParallel


_IGNORED = re.compile(
    r"""^(?:cd\s+"?\$\{0%/\*\}"?.*|\.\s+\$\{?WM_PROJECT_DIR.*RunFunctions.*|
         paraFoam\s+-touch.*|rm\s+-f\s+log\.\S+|touch\s+\S+\.foam|exit\s*\d*)$""",
    re.X,
)
_BLOCK_CD = re.compile(r"""cd\s+["']?([\w.-]+)["']?\s*(?:\|\|\s*exit\s*\d*)?""")
_RUNAPP_OPTS = {"-a", "-append", "-o", "-overwrite"}
_RUNAPP_ARGOPTS = {"-s", "-suffix", "-d", "-decomposeParDict", "-np"}
_MESH_MANAGED = {"decomposePar", "reconstructPar", "reconstructParMesh"}
#: dictionaries and folders an OpenFOAM utility reads besides ``system/<utility>Dict``
_READS = {
    "blockMesh": ("constant/polyMesh/blockMeshDict",),
    "snappyHexMesh": ("constant/triSurface", "constant/geometry"),
    "surfaceFeatureExtract": ("constant/triSurface",),
    "surfaceFeatures": ("constant/triSurface",),
}


def _script_lines(path: Path, depth: int = 0) -> list[str]:
    """The lines of an Allrun with continuations joined and ``./Allrun.*`` calls inlined."""
    text = path.read_text(errors="replace").replace("\\\n", " ")
    out: list[str] = []
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith("#") or _IGNORED.match(line):
            continue
        sub = path.parent / line[2:]
        if re.fullmatch(r"\./Allrun\.\w+", line) and depth < 3 and sub.is_file():
            out += _script_lines(sub, depth + 1)
        else:
            out.append(line)
    return out


def _split_blocks(lines: list[str]) -> tuple[list[str], list[tuple[str, list[str]]]]:
    """Top-level lines, and the ``( cd NAME || exit ... )`` blocks of a multi-stage Allrun."""
    top: list[str] = []
    blocks: list[tuple[str, list[str]]] = []
    current: list[str] | None = None
    for line in lines:
        if current is None and line == "(":
            current = []
        elif current is not None and line == ")":
            m = _BLOCK_CD.fullmatch(current[0]) if current else None
            if m and m.group(1) not in (".", ".."):  # a stage is a sub-folder, never a parent
                blocks.append((m.group(1), current[1:]))
            else:
                top += ["(", *current, ")"]
            current = None
        elif current is not None:
            current.append(line)
        else:
            top.append(line)
    if current is not None:
        top += ["(", *current]
    return top, blocks


def allrun_stages(folder: Path) -> list[str]:
    """The case folders a multi-stage ``Allrun`` runs, in its order (``[]``: none)."""
    allrun = folder / "Allrun"
    if not allrun.is_file():
        return []
    _, blocks = _split_blocks(_script_lines(allrun))
    return [name for name, _ in blocks]


def _case_lines(case: Path) -> list[str] | None:
    """The Allrun lines that prepare and run ``case``: its own Allrun, or its parent's block."""
    if (case / "Allrun").is_file():
        top, _ = _split_blocks(_script_lines(case / "Allrun"))
        return top
    parent = case.parent / "Allrun"
    if parent.is_file():
        _, blocks = _split_blocks(_script_lines(parent))
        for name, lines in blocks:
            if name == case.name:
                return lines
    return None


def _app_inputs(app: str, args: list[str]) -> tuple[str, ...]:
    """What an OpenFOAM utility reads: its dictionary, ``-dict``, listed folders, case paths."""
    region = args[args.index("-region") + 1] if "-region" in args[:-1] else None
    base = f"system/{region}" if region else "system"
    found = [f"{base}/{app}Dict", *_READS.get(app, ())]
    for i, word in enumerate(args):
        if i and args[i - 1] == "-dict":
            found.append(word)
        elif (
            not word.startswith("-")
            and (i == 0 or not args[i - 1].startswith("-"))
            and ("/" in word or word.startswith(".."))
        ):
            found.append(word)  # a case path, e.g. mapFields' source case
    return tuple(dict.fromkeys(found))


def _runapp_step(words: list[str], solver: str) -> tuple[str, list[str]] | None:
    """(log name, command) of a ``runApplication``/``runParallel`` line; None: no command."""
    i, suffix = 1, ""
    while i < len(words) and words[i].startswith("-"):
        if words[i] in _RUNAPP_ARGOPTS and i + 1 < len(words):
            suffix = words[i + 1] if words[i] in ("-s", "-suffix") else suffix
            i += 2
        elif words[i] in _RUNAPP_OPTS:
            i += 1
        else:
            break
    args = words[i:]
    if not args:
        return None
    app = solver if args[0] == "$(getApplication)" else args[0]
    return app + (f".{suffix}" if suffix else ""), [app, *args[1:]]


def _unique(name: str, taken: set[str]) -> str:
    out, k = name, 2
    while out in taken:
        out, k = f"{name}.{k}", k + 1
    taken.add(out)
    return out


def _plan_allrun(case: Path, lines: list[str], solver: str, env: dict[str, str]) -> _StepPlan:
    plan = _StepPlan([], [], [])
    seen_solver = False
    names: set[str] = set()
    for line in lines:
        try:
            words = shlex.split(line, comments=True)
        except ValueError:
            plan.not_run.append(f"{line} (not shell lptfoam can read)")
            continue
        if not words:
            continue
        if words[0] == "restore0Dir":
            step = PrepStep("restore0Dir", ("restore0Dir",), "restore0", line, ("0.orig",))
            plan.pre.append(step)
            continue
        if words[0] in ("runApplication", "runParallel"):
            found = _runapp_step(words, solver)
            if found is None:
                continue
            name, command = found
            if command[0] == solver:
                seen_solver = True
                plan.parallel = words[0] == "runParallel"
            elif command[0] in _MESH_MANAGED:
                continue  # lptfoam decomposes and reconstructs itself (--np)
            elif seen_solver:
                plan.post.append((name, command))
            else:
                inputs = _app_inputs(command[0], command[1:])
                plan.pre.append(PrepStep(_unique(name, names), tuple(command), "openfoam", line,
                                         inputs))  # fmt: skip
            continue
        shell = shell_step(line, case, env)
        if isinstance(shell, str):
            plan.not_run.append(f"{line} ({shell})")
        elif seen_solver:
            plan.not_run.append(f"{line} (after the solver: lptfoam runs only utilities there)")
        else:
            plan.pre.append(PrepStep(_unique(shell.name, names), command_for(line), "shell",
                                     line, shell.inputs))  # fmt: skip
    if plan.not_run:
        shown = plan.not_run[:5]
        plan.notes.append("Allrun lines lptfoam cannot run (not run): " + " | ".join(shown)
                          + (" ..." if len(plan.not_run) > 5 else ""))  # fmt: skip
    return plan


def _has_mesh(case: Path) -> bool:
    return any((case / "constant" / "polyMesh" / f).exists() for f in ("faces", "faces.gz"))


def _plan_steps(
    case: Path, solver: str, env: dict[str, str] | None = None, made: frozenset[str] = frozenset()
) -> _StepPlan:
    """What to run besides the solver (``env``: the utilities' environment, for shell lines;
    ``made``: the steps the last run record holds, which lptfoam took again to check them)."""
    lines = None if (case / PLAN_FILE).exists() else _case_lines(case)
    if (case / PLAN_FILE).exists() and (case / "Allpre").is_file():
        # lptfoam's own case: Allpre makes the mesh and runs the precursor (if any); it skips
        # what is already done
        return _StepPlan([PrepStep("Allpre", ("sh", "./Allpre"), "allpre", "")], [], [])
    plan = _plan_allrun(case, lines, solver, env or {}) if lines is not None else None
    if plan is None:
        plan = _StepPlan([], [], [])
        if (case / "0.orig").is_dir() and (not (case / "0").exists() or "restore0Dir" in made):
            plan.pre.append(PrepStep("restore0Dir", ("restore0Dir",), "restore0", "", ("0.orig",)))
    if not any(s.kind == "openfoam" for s in plan.pre) and (
        not _has_mesh(case) or "blockMesh" in made  # lptfoam made this mesh: is it current?
    ):
        for d in ("system", "constant/polyMesh"):
            if any((case / d / f).exists() for f in ("blockMeshDict", "blockMeshDict.gz")):
                inputs = ("system/blockMeshDict", "constant/polyMesh/blockMeshDict")
                plan.pre.append(PrepStep("blockMesh", ("blockMesh",), "openfoam", "", inputs))
                break
    return plan


def _check_renumber(case: Path, plan: _StepPlan, parallel: bool) -> None:
    steps = [list(s.command) for s in plan.pre] + [c for _, c in plan.post]
    if not any(c[0] == "renumberMesh" for c in steps):
        return
    decomposed = parallel or bool(list_processor_dirs(case, refuse_collated=False))
    if decomposed and cloud_names(case):
        raise RunRefused(
            f"{case}: its Allrun runs renumberMesh on a decomposed case with a cloud: "
            "renumbering the processor meshes corrupts the parcels' barycentric coordinates "
            "(they refer to cell and tet indices). Renumber the undecomposed mesh before "
            "decomposing and injecting, or remove renumberMesh from the Allrun."
        )
