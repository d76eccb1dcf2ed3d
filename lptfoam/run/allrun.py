"""Which steps a case needs besides the solver: a tutorial-style ``Allrun``, or the defaults.

lptfoam's own cases run their ``Allpre``; anyone's case runs the ``runApplication`` lines of its
``Allrun`` before and after the solver (decomposition and reconstruction are lptfoam's own); a
case with a ``blockMeshDict`` and no mesh gets ``blockMesh``. lptfoam never renumbers a mesh:
``renumberMesh`` is refused for a decomposed case with a cloud.
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass
from pathlib import Path

from lptfoam.foam.casedir import PLAN_FILE, list_processor_dirs

from .context import cloud_names
from .errors import RunRefused

__all__: list[str] = []


@dataclass
class _StepPlan:
    """The steps besides the solver, and what was noticed reading the case."""

    pre: list[tuple[str, list[str]]]  # (log name, command) before the solver
    post: list[tuple[str, list[str]]]  # after a successful solver run
    restore0: bool
    notes: list[str]


_IGNORED = re.compile(
    r"""^(?:cd\s+"?\$\{0%/\*\}"?.*|\.\s+\$\{?WM_PROJECT_DIR.*RunFunctions.*|
         paraFoam\s+-touch.*|rm\s+-f\s+log\.\S+|touch\s+\S+\.foam|exit\s*\d*)$""",
    re.X,
)
_RUNAPP_OPTS = {"-a", "-append", "-o", "-overwrite"}
_RUNAPP_ARGOPTS = {"-s", "-suffix", "-d", "-decomposeParDict", "-np"}
_MESH_MANAGED = {"decomposePar", "reconstructPar", "reconstructParMesh"}


def _allrun_lines(path: Path, depth: int = 0) -> tuple[list[list[str]], list[str]]:
    """Commands of a tutorial ``Allrun`` (RunFunctions style) and the lines not understood."""
    text = path.read_text(errors="replace").replace("\\\n", " ")
    cmds: list[list[str]] = []
    unknown: list[str] = []
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith("#") or _IGNORED.match(line):
            continue
        if re.fullmatch(r"\./Allrun\.\w+", line) and depth < 3:
            sub = path.parent / line[2:]
            if sub.is_file():
                c, u = _allrun_lines(sub, depth + 1)
                cmds += c
                unknown += u
                continue
        try:
            words = shlex.split(line, comments=True)
        except ValueError:
            unknown.append(line)
            continue
        if words and words[0] in ("runApplication", "runParallel", "restore0Dir"):
            cmds.append(words)
        else:
            unknown.append(line)
    return cmds, unknown


def _plan_steps(case: Path, solver: str) -> _StepPlan:
    """What to run besides the solver."""
    notes: list[str] = []
    has_mesh = any((case / "constant" / "polyMesh" / f).exists() for f in ("faces", "faces.gz"))
    start_dir = case / "0"
    restore0 = not start_dir.exists() and (case / "0.orig").is_dir()
    allrun = case / "Allrun"
    pre: list[tuple[str, list[str]]] = []
    post: list[tuple[str, list[str]]] = []
    if (case / PLAN_FILE).exists() and (case / "Allpre").is_file():
        # lptfoam's own case: Allpre makes the mesh and runs the precursor (if any); it skips
        # what is already done
        pre = [("Allpre", ["sh", "./Allpre"])]
    elif allrun.is_file() and not (case / PLAN_FILE).exists():
        cmds, unknown = _allrun_lines(allrun)
        if unknown:
            notes.append(
                "Allrun lines not understood (not run): " + " | ".join(unknown[:5])
                + (" ..." if len(unknown) > 5 else "")
            )  # fmt: skip
        seen_solver = False
        for words in cmds:
            if words[0] == "restore0Dir":
                restore0 = restore0 or (case / "0.orig").is_dir()
                continue
            args, i, suffix = [], 1, ""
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
                continue
            app = solver if args[0] == "$(getApplication)" else args[0]
            if app == solver:
                seen_solver = True
                continue
            if app in _MESH_MANAGED:
                continue  # lptfoam decomposes and reconstructs itself (--np)
            name = app + (f".{suffix}" if suffix else "")
            (post if seen_solver else pre).append((name, [app, *args[1:]]))
        if pre and has_mesh:
            notes.append(
                "the mesh exists: Allrun preparation steps skipped ("
                + ", ".join(n for n, _ in pre) + ")"
            )  # fmt: skip
            pre = []
    if (
        not pre
        and not has_mesh
        and any(
            (case / d / f).exists()
            for d in ("system", "constant/polyMesh")
            for f in ("blockMeshDict", "blockMeshDict.gz")
        )
    ):
        pre = [("blockMesh", ["blockMesh"])]
    return _StepPlan(pre, post, restore0, notes)


def _check_renumber(case: Path, plan: _StepPlan, parallel: bool) -> None:
    steps = [c for _, c in plan.pre + plan.post]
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
