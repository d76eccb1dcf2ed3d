"""Folders that hold several cases run one after the other (the hopper tutorial: a filling
stage, then an emptying stage that maps the first one's parcels with ``mapFields``).

Such a folder has no ``system/controlDict`` of its own; its ``Allrun`` runs each stage in a
``( cd STAGE || exit ... )`` block. ``lptfoam run FOLDER`` runs the stages in that order, each
with the lines of its block (``mapFields`` included: :mod:`.allrun` reads a stage's steps from
its parent's block).
"""

from __future__ import annotations

from pathlib import Path

from .allrun import allrun_stages
from .errors import RunRefused

__all__ = ["describe_stages", "stage_cases"]


def _is_case(path: Path) -> bool:
    return (path / "system" / "controlDict").is_file()


def stage_cases(folder: Path) -> list[Path]:
    """The cases ``lptfoam run FOLDER`` runs, in order: the folder itself if it is a case, or
    the stages of a multi-stage folder in its Allrun's order. :class:`RunRefused` (listing the
    cases it holds, if any) for a folder that is neither."""
    if _is_case(folder):
        return [folder]
    held = sorted(p.name for p in folder.iterdir() if p.is_dir() and _is_case(p))
    order = allrun_stages(folder)
    if order and all(_is_case(folder / name) for name in order):
        return [folder / name for name in order]
    if not held:
        raise RunRefused(f"{folder}: not an OpenFOAM case (no system/controlDict)")
    why = (
        f"its Allrun runs {', '.join(order)}, not all of them cases"
        if order
        else "no Allrun gives their order"
    )
    raise RunRefused(
        f"{folder} is not a case; it holds {len(held)} ({', '.join(held)}), but {why}: run each"
        f" with lptfoam run {folder}/<name>"
    )


def describe_stages(folder: Path, stages: list[Path]) -> str:
    """The one line that tells what a multi-stage folder holds and the order it is run in."""
    names = " -> ".join(p.name for p in stages)
    return (
        f"{folder} holds {len(stages)} cases, run by its Allrun in this order: {names};"
        " lptfoam runs them in that order, each with the steps of its Allrun block"
    )
