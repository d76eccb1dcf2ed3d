"""Preparation that never lies: which steps a rerun repeats, and the record of every step.

Each preparation step (:class:`~lptfoam.run.allrun.PrepStep`) is recorded in the run record
(``lptfoam-run.json``, list ``prep``) with its outcome and a fingerprint of the files it reads,
taken when the preparation ended; the mesh (``constant/polyMesh``) is fingerprinted then too.
A rerun skips a step only when the record says it succeeded with the same command, none of its
inputs changed since, the mesh is the one the preparation left, and no step before it is
repeated; otherwise it repeats the step and every step after it. Every skipped or repeated
step is listed with the reason, so a stale mesh is never taken for a prepared one.

Fingerprints: a file is its sha256 (its size and modification time above 64 MB); a folder is
the sha256 of the names, sizes and modification times of its files (lptfoam's own files and
logs left out, so a report written into a source case does not count as a change).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lptfoam.foam.casedir import METRICS_FILE, REPORT_FILE, RUN_FILE

from .allrun import PrepStep

__all__ = ["MESH", "PrepDecision", "decide", "fingerprints", "previous_prep", "prep_entry"]

#: the pseudo-input that stands for the mesh the preparation left
MESH = "constant/polyMesh"
_BIG = 64 << 20


def _skipped_name(name: str) -> bool:
    return name.startswith(("log.", "lptfoam-", ".lptfoam")) or name in (METRICS_FILE,
                                                                          REPORT_FILE)  # fmt: skip


def _file_print(path: Path) -> str:
    st = path.stat()
    if st.st_size > _BIG:
        return f"size {st.st_size} mtime {st.st_mtime_ns}"
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return "sha256 " + h.hexdigest()


def _tree_print(path: Path) -> str:
    h = hashlib.sha256()
    for root, dirs, files in os.walk(path):
        dirs[:] = sorted(d for d in dirs if not _skipped_name(d))
        for name in sorted(files):
            if _skipped_name(name):
                continue
            p = Path(root) / name
            with contextlib.suppress(OSError):
                st = p.stat()
                h.update(f"{p.relative_to(path)} {st.st_size} {st.st_mtime_ns}\n".encode())
    return "tree " + h.hexdigest()


def fingerprint(case: Path, rel: str) -> str:
    """The state of one input: ``missing``, a file's hash, or a folder's listing hash."""
    path = Path(rel) if Path(rel).is_absolute() else case / rel
    try:
        if path.is_dir():
            return _tree_print(path)
        if path.is_file():
            return _file_print(path)
        gz = path.with_name(path.name + ".gz")
        if gz.is_file():
            return "gz " + _file_print(gz)
    except OSError as err:
        return f"unreadable ({err.strerror})"
    return "missing"


def fingerprints(case: Path, inputs: tuple[str, ...]) -> dict[str, str]:
    return {rel: fingerprint(case, rel) for rel in inputs}


def mesh_print(case: Path) -> str:
    return fingerprint(case, MESH)


def previous_prep(case: Path) -> tuple[list[dict[str, Any]], str | None]:
    """The ``prep`` entries and mesh fingerprint of the case's last run record (none: [])."""
    try:
        record = json.loads((case / RUN_FILE).read_text())
    except (OSError, ValueError):
        return [], None
    prep = record.get("prep") if isinstance(record, dict) else None
    if not isinstance(prep, list):
        return [], None
    mesh = record.get("prep_mesh")
    return [p for p in prep if isinstance(p, dict)], mesh if isinstance(mesh, str) else None


@dataclass
class PrepDecision:
    """Whether to run a step, and why (the reason is recorded and shown)."""

    step: PrepStep
    run: bool
    reason: str


def decide(case: Path, steps: list[PrepStep], previous: list[dict[str, Any]],
           mesh: str | None) -> list[PrepDecision]:  # fmt: skip
    """Skip what the last preparation did with the same inputs; repeat from the first doubt."""
    if not previous or any(s.kind == "allpre" for s in steps):
        # lptfoam's own Allpre skips by itself what is already done
        return [PrepDecision(s, True, "") for s in steps]
    by_index = {i: p for i, p in enumerate(previous)}
    out: list[PrepDecision] = []
    repeat_from: str | None = None
    mesh_now = mesh_print(case)
    for i, step in enumerate(steps):
        if repeat_from is not None:
            out.append(PrepDecision(step, True, f"repeated: after {repeat_from}, which runs"))
            continue
        old = by_index.get(i)
        why = _doubt(case, step, old, mesh, mesh_now)
        if why:
            repeat_from = step.name
            out.append(PrepDecision(step, True, f"repeated: {why}"))
        else:
            out.append(PrepDecision(step, False, "skipped: done by the last run, inputs unchanged"))
    return out


def _doubt(case: Path, step: PrepStep, old: dict[str, Any] | None, mesh: str | None,
           mesh_now: str) -> str:  # fmt: skip
    """Why ``step`` cannot be taken as done ("" if it can)."""
    if old is None or old.get("name") != step.name or old.get("command") != list(step.command):
        return "the last run had no such step (the Allrun changed)"
    if not old.get("ok"):
        return f"it did not succeed in the last run ({old.get('status', 'not run')})"
    recorded = old.get("inputs") or {}
    for rel in step.inputs:
        now = fingerprint(case, rel)
        if recorded.get(rel) != now:
            was = recorded.get(rel, "not recorded")
            what = "new" if was == "missing" else ("removed" if now == "missing" else "changed")
            return f"its input {rel} is {what} since the last run"
    if mesh is not None and mesh_now != mesh:
        gone = mesh_now == "missing"
        return f"the mesh ({MESH}) is {'missing' if gone else 'not the one the last run left'}"
    if step.kind == "restore0" and not (case / "0").is_dir():
        return "the 0 folder is missing"
    return ""


def prep_entry(case: Path, decision: PrepDecision, status: str, ok: bool) -> dict[str, Any]:
    """The run record's entry of one step (inputs fingerprinted now: the end of preparation)."""
    step = decision.step
    return {
        "name": step.name,
        "command": list(step.command),
        "line": step.line,
        "kind": step.kind,
        "status": status,  # "ran" | "failed" | "skipped" | "not run"
        "ok": ok,
        "reason": decision.reason,
        "inputs": fingerprints(case, step.inputs) if ok else {},
    }
