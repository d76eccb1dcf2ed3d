"""Each case's scene and plan, built and checked before any case of a sweep is written.

:func:`check_cases` builds every case's scene through :func:`lptfoam.scene.parse_scene` (and
its plan), so a value out of range is refused with the axis and the field named; a raw
OpenFOAM entry must name an existing keyword of the generated case.
"""

from __future__ import annotations

import copy
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

from lptfoam.sweep.cases import CaseSpec, _dedupe, short
from lptfoam.sweep.errors import SweepError
from lptfoam.sweep.paths import PathError, format_path, parse_path, set_path

if TYPE_CHECKING:  # the schema is the orchestrator's; a task builds its case without it
    from lptfoam.sweep.spec import Sweep


def variant_data(base: dict[str, Any], case: CaseSpec) -> tuple[dict[str, Any], dict[str, Any]]:
    """The case's scene mapping, and ``{resolved field path: (origin, value)}``."""
    data = copy.deepcopy(base)
    origins: dict[str, Any] = {}
    for path, value, origin in case.scene_sets:
        try:
            resolved = set_path(data, parse_path(path), value)
        except PathError as exc:
            raise _Attributed(origin, path, str(exc)) from None
        origins[format_path(resolved)] = (origin, value)
    return data, origins


class _Attributed(Exception):
    def __init__(self, origin: str, path: str, msg: str):
        super().__init__(msg)
        self.origin, self.path, self.msg = origin, path, msg


def _origin_of(loc: str, origins: dict[str, Any]) -> tuple[str, Any] | None:
    """``(origin, value shown)`` of the setter behind a scene error at ``loc``, if any.

    The setter of ``loc`` itself, of a table holding it, or of a field inside it.
    """
    if loc in origins:
        return origins[loc]
    for path, (origin, _) in origins.items():
        if loc.startswith(path + ".") or loc.startswith(path + "["):
            return origin, None
    for path, (origin, value) in origins.items():
        if path.startswith(loc + ".") or path.startswith(loc + "["):
            return f"{origin} ({path} = {short(value)})", None
    return None


def build_scene(
    base: dict[str, Any], case: CaseSpec, source: str = "", mesh_dirs: tuple[str, str] = ("", "")
) -> tuple[Any, Any]:
    """Scene and plan of ``case``; raises :class:`SweepError` naming the axis and the field.

    ``mesh_dirs`` = (the base scene's folder, the sweep file's folder): a relative
    ``domain.mesh`` starts from the folder of the file that gave its value (empty: the
    current directory). The stored values stay as written, so case ids and the sweep's
    digest do not depend on where the project lives.
    """
    from lptfoam.advisor.advise import advise
    from lptfoam.scene import SceneError, parse_scene

    where = source or case.case_id
    try:
        data, origins = variant_data(base, case)
    except _Attributed as a:
        raise SweepError(where, [(a.origin, f"{a.msg} [{case.describe()}]")]) from None
    scene_dir, sweep_dir = mesh_dirs
    folder = sweep_dir if "domain.mesh" in origins else scene_dir
    try:
        scene = parse_scene(data, f"{where} {case.describe()}", base_dir=folder or None)
    except SceneError as err:
        problems = []
        for loc, msg in err.problems:
            found = _origin_of(loc, origins)
            if found is not None:
                origin, value = found
                shown = f" = {short(value)}" if value is not None else ""
                problems.append((origin, f"{loc}{shown}: {msg}"))
            else:
                problems.append((case.describe(), f"{loc}: {msg}"))
        raise SweepError(where, problems) from None
    try:
        plan = advise(scene)
    except ValueError as exc:
        raise SweepError(
            where, [(case.describe(), f"the advisor refuses this scene: {exc}")]
        ) from None
    return scene, plan


def _check_chunk(args: tuple[dict[str, Any], str, list[dict[str, Any]], int, tuple]) -> Any:
    """Problems of some cases, and the index of the first that builds (a pool task)."""
    base, source, chunk, limit, mesh_dirs = args
    problems: list[tuple[str, str]] = []
    first = None
    for d in chunk:
        case = CaseSpec.from_dict(d)
        try:
            build_scene(base, case, source, mesh_dirs)
        except SweepError as err:
            problems.extend(err.problems)
            if len(problems) >= limit:
                break
            continue
        if first is None:
            first = case.index
    return problems, first


def check_cases(sweep: Sweep, cases: list[CaseSpec], limit: int = 200, workers: int = 1) -> None:
    """Build every case's scene and plan; raise one :class:`SweepError` listing the problems.

    Also checks that each raw OpenFOAM entry names an existing keyword of the generated case
    (on the first case that builds). Large sweeps are checked by ``workers`` processes.
    """
    problems: list[tuple[str, str]] = []
    first = None
    workers = max(1, min(workers, len(cases) // 100))  # a pool pays off from ~100 cases on
    if workers == 1:
        problems, first = _check_chunk((sweep.base, sweep.source, [c.to_dict() for c in cases],
                                        limit, sweep.mesh_dirs))  # fmt: skip
    else:
        import concurrent.futures as cf
        import multiprocessing as mp

        chunks = [[c.to_dict() for c in cases[k::workers]] for k in range(workers)]
        ctx = mp.get_context("spawn")
        with cf.ProcessPoolExecutor(workers, mp_context=ctx) as pool:
            jobs = [(sweep.base, sweep.source, ch, limit, sweep.mesh_dirs) for ch in chunks]
            for part, f in pool.map(_check_chunk, jobs):
                problems += part
                if f is not None and (first is None or f < first):
                    first = f
    if first is None and not problems:
        problems.append(("design", "the design has no cases"))
    if first is not None and not problems:
        case = next(c for c in cases if c.index == first)
        scene, plan = build_scene(sweep.base, case, sweep.source, sweep.mesh_dirs)
        problems += _check_foam_keys(sweep, case, scene, plan)
    if problems:
        raise SweepError(sweep.source, _dedupe(problems))


def _check_foam_keys(sweep: Sweep, case: CaseSpec, scene: Any, plan: Any) -> list[tuple[str, str]]:
    entries = {(f, k, o) for f, k, _, o in case.foam_sets}
    if not entries:
        return []
    from lptfoam.case.context import build_context
    from lptfoam.case.writer import render_files

    files = render_files(build_context(scene, plan, n_procs=case.n_procs))
    problems = []
    with tempfile.TemporaryDirectory(prefix="lptfoam-sweep-check-") as tmp:
        for file, key, origin in sorted(entries):
            if file not in files:
                problems.append(
                    (
                        origin,
                        f"the generated case has no file {file} (it has "
                        f"{', '.join(sorted(files))})",
                    )
                )
                continue
            path = Path(tmp) / file.replace("/", "__")
            path.write_text(files[file])
            msg = _missing_key(path, key)
            if msg:
                problems.append((origin, f"{file}: {msg}"))
    return problems


def _missing_key(path: Path, key: str) -> str | None:
    from foamlib import FoamFile

    keys = tuple(key.split("/"))
    f = FoamFile(path)
    try:
        if keys in f:
            return None
    except Exception as exc:  # foamlib could not parse the file
        return f"cannot read it with foamlib: {exc}"
    parent = keys[:-1]
    try:
        here = f[(parent[0], *parent[1:])] if parent else f  # foamlib's key: a non-empty tuple
        siblings = sorted(str(k) for k in here if k is not None)  # type: ignore[union-attr]
    except Exception:
        siblings = []
    import difflib

    close = difflib.get_close_matches(keys[-1], siblings, n=1)
    hint = f"; did you mean {'/'.join((*parent, close[0]))!r}?" if close else ""
    return f"no entry {key!r}{hint} (raw entries may only change existing keywords)"
