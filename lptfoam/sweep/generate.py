"""Writing one case of a sweep: atomically, and only once its scene and plan are built.

:func:`write_variant` writes the scene's case (``write_case``), then the raw OpenFOAM entries
(through foamlib, values checked by the case formatter), then the sweep record, and only then
renames it into place.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

from lptfoam.foam.casedir import CaseDir
from lptfoam.sweep.cases import CaseSpec
from lptfoam.sweep.errors import SweepError
from lptfoam.sweep.scenes import build_scene
from lptfoam.sweep.targets import check_foam_value


class GenerationError(RuntimeError):
    """The case could not be written (its scene, plan or a raw entry failed)."""


def is_fresh(case_dir: Path, case: CaseSpec) -> bool:
    """A folder :func:`write_variant` wrote for exactly this case and nobody has run yet."""
    try:
        rec = json.loads(CaseDir(case_dir).sweep_file.read_text())
    except (OSError, ValueError):
        return False
    if rec.get("case_id") != case.case_id or CaseDir(case_dir).status_file.exists():
        return False
    return not any(p.name.startswith("log.") for p in case_dir.iterdir())


def write_variant(
    base: dict[str, Any],
    case: CaseSpec,
    dest: str | Path,
    sweep_name: str = "",
    mesh_dirs: tuple[str, str] = ("", ""),
) -> tuple[Path, Any, Any]:
    """Write ``case`` into ``dest`` (replacing it) atomically; returns (path, scene, plan).
    ``mesh_dirs``: see :func:`build_scene`."""
    from lptfoam.case.writer import write_case

    dest = Path(dest).resolve()
    try:
        scene, plan = build_scene(base, case, mesh_dirs=mesh_dirs)
    except SweepError as err:
        raise GenerationError("; ".join(f"{w}: {m}" for w, m in err.problems)) from None
    dest.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", suffix=".gen", dir=dest.parent))
    try:
        built = stage / dest.name
        try:
            write_case(scene, plan, built, n_procs=case.n_procs)
        except ValueError as exc:  # the formatter refused a value
            raise GenerationError(f"cannot write the case: {exc}") from None
        apply_foam_entries(built, case.foam_sets)
        record = {"sweep": sweep_name, **case.to_dict()}
        CaseDir(built).sweep_file.write_text(json.dumps(record, indent=2, default=str))
        if dest.exists():
            old = stage / "old"
            os.replace(dest, old)
        os.replace(built, dest)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    return dest, scene, plan


def apply_foam_entries(case_dir: Path, entries: list[tuple[str, str, Any, str]]) -> None:
    """Set raw OpenFOAM entries: only existing keywords, only formatter-safe values."""
    if not entries:
        return
    from lptfoam.foam.dictionary import MissingEntry, set_entries

    by_file: dict[str, list[tuple[str, Any, str]]] = {}
    for file, key, value, origin in entries:
        by_file.setdefault(file, []).append((key, value, origin))
    for file, items in by_file.items():
        path = case_dir / file
        if not path.is_file():
            raise GenerationError(f"{items[0][2]}: the case has no file {file}")
        for _, value, _ in items:
            check_foam_value(value)
        origins = {tuple(key.split("/")): origin for key, _, origin in items}
        try:
            set_entries(path, {tuple(key.split("/")): value for key, value, _ in items})
        except MissingEntry as err:
            raise GenerationError(
                f"{origins[err.keys]}: {file} has no entry {'/'.join(err.keys)!r}"
            ) from None
