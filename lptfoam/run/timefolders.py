"""Time folders of a case: which are complete, quarantine of the others, resume bookkeeping.

Time folders left incomplete by a killed solver are moved to ``.lptfoam-incomplete/`` (never
deleted); a resumed run keeps the write times of an uninterrupted one (:func:`_aligned_writes`).
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

from lptfoam.foam.casedir import INCOMPLETE_DIR, common_times, list_times

from .context import _num
from .logparse import parse_log

__all__ = ["quarantine_incomplete", "quarantine_uncommon"]


def _time_dirs(case: Path) -> list[tuple[float, str]]:
    """Numeric time folders of ``case`` (none if the folder does not exist)."""
    return list_times(case) if case.is_dir() else []


def _files(d: Path) -> set[Path]:
    return {p.relative_to(d) for p in d.rglob("*") if p.is_file()}


def _incomplete_times(case: Path, start: float = 0.0, last_complete: float | None = None):
    """Written times (after ``start``) that are not complete.

    A time is incomplete when its file set lacks files of another written time (a solver
    killed while writing leaves a folder with only some files), or when it is later than
    ``last_complete`` (the last time step the solver log shows as finished: OpenFOAM prints
    ``ExecutionTime`` after writing).
    """
    times = [t for t in _time_dirs(case) if t[0] > start]
    sets = {name: _files(case / name) for _, name in times}
    full: set[Path] = set().union(*sets.values()) if sets else set()
    bad = []
    for value, name in times:
        if sets[name] != full or (
            last_complete is not None and value > last_complete * (1 + 1e-9) + 1e-12
        ):
            bad.append(name)
    return bad


def quarantine_incomplete(
    case: Path, start: float = 0.0, last_complete: float | None = None
) -> list[str]:
    """Move incomplete time folders to ``.lptfoam-incomplete/`` (kept, never deleted)."""
    moved = []
    for name in _incomplete_times(case, start, last_complete):
        dest = case / INCOMPLETE_DIR / name
        dest.parent.mkdir(exist_ok=True)
        if dest.exists():
            shutil.rmtree(dest)
        shutil.move(str(case / name), dest)
        moved.append(name)
    return moved


def quarantine_uncommon(dirs: list[Path], start: float = 0.0) -> set[str]:
    """Move the times (after ``start``) that not every processor folder has (a decomposed run
    killed while writing) to ``.lptfoam-incomplete/`` of their processor."""
    common = {n for _, n in common_times(dirs)}
    moved: set[str] = set()
    for d in dirs:
        for _, name in _time_dirs(d):
            if _num(name) is not None and float(name) > start and name not in common:
                dest = d / INCOMPLETE_DIR / name
                dest.parent.mkdir(exist_ok=True)
                shutil.rmtree(dest, ignore_errors=True)
                shutil.move(str(d / name), dest)
                moved.add(name)
    return moved


def _last_complete_step(case: Path, solver: str) -> float | None:
    """Time of the last finished step in the newest solver log (None: no log)."""
    logs = [p for p in case.glob(f"log.{solver}*") if p.is_file()] if solver else []
    if not logs:
        return None
    newest = max(logs, key=lambda p: p.stat().st_mtime)
    recs = [r for r in parse_log(newest).records if r.complete]
    return recs[-1].time if recs else None


def _aligned_writes(control: dict[str, Any], resume_time: float, start: float) -> dict | None:
    """controlDict entries that keep an uninterrupted run's write times after a resume.

    ``writeControl runTime`` counts write intervals from the time a run starts, so resuming
    from a time written by Ctrl-C (between two scheduled writes) would shift every later write
    and miss endTime. ``writeControl timeStep`` counts the absolute time-step index (restored
    from ``uniform/time``), so with a fixed deltaT that divides writeInterval into N steps,
    ``timeStep`` / N writes exactly where the uninterrupted run writes. None when no change is
    needed or possible (adjustable time step, a writeInterval that is not a whole number of steps).
    """
    if str(control.get("adjustTimeStep", "no")).lower() in ("yes", "on", "true", "1"):
        return None
    wc = str(control.get("writeControl", ""))
    wi, dt = _num(control.get("writeInterval")), _num(control.get("deltaT"))
    if wc not in ("runTime", "adjustableRunTime") or not wi or not dt or wi <= 0 or dt <= 0:
        return None
    n = round(wi / dt)
    if n < 1 or abs(n * dt - wi) > 1e-6 * wi:
        return None
    k = (resume_time - start) / wi
    if abs(k - round(k)) < 1e-6:
        return None  # on the schedule already
    return {"writeControl": "timeStep", "writeInterval": n}


def _next_resume_index(case: Path, solver: str) -> int:
    k = 1
    while (case / f"log.{solver}.resume{k}").exists():
        k += 1
    return k
