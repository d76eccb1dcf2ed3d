"""Running a sweep: prepare its folder, decide which cases run, hand them to a backend.

:func:`prepare` checks the sweep file and every case, then writes the manifest and the store;
:func:`run_sweep` takes the sweep's lock, ingests the case folders' status files, plans the
run (:func:`plan_run`: finished cases are skipped, cases a live job holds are left alone) and
lets the :class:`~lptfoam.sweep.backends.base.Backend` run the rest (:func:`preview`: what it
would do, for ``--dry-run``). The backends know nothing of each other: what the live jobs
of any backend hold comes from :func:`held_by_jobs`.
"""

from __future__ import annotations

import contextlib
import os
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from lptfoam.foam.atomic import write_json_atomic
from lptfoam.sweep.backends import BACKENDS
from lptfoam.sweep.backends.base import Backend, RunPlan
from lptfoam.sweep.cases import CaseSpec, build_cases
from lptfoam.sweep.scenes import check_cases
from lptfoam.sweep.spec import Sweep, SweepError, load_sweep
from lptfoam.sweep.store import Store
from lptfoam.sweep.sweepdir import SweepDir, collect, mesh_dirs, read_json
from lptfoam.sweep.view import SweepView

MANIFEST_VERSION = 1


def prepare(sweep_file: str | Path, out: str | Path | None = None) -> tuple[Sweep, SweepDir]:
    """Check the sweep and every case, then write (or update) the manifest and the store.

    Nothing is written if any case is invalid (:class:`SweepError`).
    """
    sweep = load_sweep(sweep_file)
    cases = build_cases(sweep)
    check_cases(sweep, cases, workers=os.cpu_count() or 1)
    sd = SweepDir(out if out is not None else Path("runs") / sweep.name)
    digest = sweep.digest()
    old = read_json(sd.manifest_path)
    if old is not None and old.get("name") not in (None, sweep.name):
        raise SweepError(
            str(sweep_file),
            [
                (
                    "name",
                    f"{sd.root} holds sweep "
                    f"{old.get('name')!r}, not {sweep.name!r}; use another -o",
                )
            ],
        )
    sd.root.mkdir(parents=True, exist_ok=True)
    if old is None or old.get("digest") != digest:
        if old is not None:
            with sd.store() as store:
                refresh(sd, store)
                busy = [
                    r["case_id"]
                    for r in store.rows()
                    if r["status"] == "queued"
                    or (r["status"] == "running" and r["backend"] == "slurm")
                ]
            if busy:
                raise SweepError(
                    str(sweep_file),
                    [
                        (
                            "(sweep)",
                            f"the sweep file changed while "
                            f"{len(busy)} case(s) are queued or running on Slurm; wait "
                            "for them or cancel them (scancel) first",
                        )
                    ],
                )
        manifest = {
            "version": MANIFEST_VERSION,
            "name": sweep.name,
            "digest": digest,
            "written": time.time(),
            "spec": sweep.spec_dict(),
            "base": sweep.base,
            "cases": [c.to_dict() for c in cases],
        }
        write_json_atomic(sd.manifest_path, manifest)
        (sd.root / "sweep.toml").write_text(sweep.text)
    with sd.store() as store:
        store.sync_cases(cases, sd.case_path)
        store.set_meta("name", sweep.name)
        store.set_meta("digest", digest)
    return sweep, sd


def held_by_jobs(sd: SweepDir, store: Store) -> set[str]:
    """Cases that live jobs of any backend hold (queued or running on Slurm, say)."""
    return set().union(*(cls(sd).held(store) for cls in BACKENDS.values()))


def refresh(sd: SweepDir, store: Store) -> None:
    """Bring the store in line with every backend's jobs, as far as they answer."""
    for cls in BACKENDS.values():
        with contextlib.suppress(Exception):  # a scheduler that is not there: the rows stand
            cls(sd).refresh(store)


def plan_run(
    sd: SweepDir,
    store: Store,
    cases: list[CaseSpec],
    *,
    retry_failed: bool = False,
    held: set[str] | None = None,
) -> RunPlan:
    """Which cases to run, which to wait for (a live local worker holds their lock), which
    to skip (finished, or held by a live job)."""
    plan = RunPlan()
    held = held or set()
    rows = {r["case_id"]: r for r in store.rows()}

    def skip(why: str) -> None:
        plan.skipped[why] = plan.skipped.get(why, 0) + 1

    for case in cases:
        status = (rows.get(case.case_id) or {"status": "pending"})["status"]
        if status == "ok":
            skip("ok")
        elif status == "failed" and not retry_failed:
            skip("failed (rerun with --retry-failed)")
        elif case.case_id in held:
            skip("queued or running on Slurm")
        elif sd.case_locked(case.case_id):
            plan.wait.append(case)
        else:
            plan.todo.append(case)
    return plan


@contextlib.contextmanager
def _planned(
    sd: SweepDir, cases: list[CaseSpec], backend: Backend, retry_failed: bool
) -> Iterator[tuple[Store, RunPlan]]:
    """Under the sweep's lock: the store, with the status files ingested, and the run's plan."""
    backend.check(cases)
    with sd.orchestrator_lock(), sd.store() as store:
        collect(sd, store)  # results that tasks of a killed orchestrator wrote meanwhile
        held = held_by_jobs(sd, store)
        yield store, plan_run(sd, store, cases, retry_failed=retry_failed, held=held)


def run_sweep(
    sd: SweepDir,
    cases: list[CaseSpec],
    backend: Backend,
    view: SweepView,
    *,
    retry_failed: bool = False,
) -> dict[str, int]:
    """Run (or resume) the sweep with ``backend``; returns the store's status counts after.

    Raises ValueError for cases the backend cannot run, :class:`~.sweepdir.SweepBusy` if
    another orchestrator holds the sweep.
    """
    with _planned(sd, cases, backend, retry_failed) as (store, plan):
        backend.execute(store, plan, view)
        return store.counts()


def preview(
    sd: SweepDir, cases: list[CaseSpec], backend: Backend, *, retry_failed: bool = False
) -> str:
    """What :func:`run_sweep` would do now (``--dry-run``); runs and submits nothing."""
    with _planned(sd, cases, backend, retry_failed) as (_, plan):
        return backend.preview(plan)


def generate(sd: SweepDir, cases: list[CaseSpec], workers: int = 1) -> dict[str, Any]:
    """Write the case folders ahead of running them (skipping fresh ones), in parallel.

    Returns ``{"written": n, "skipped": n, "failed": [(case_id, why), ...]}``.
    """
    from lptfoam.sweep.generate import is_fresh

    with sd.store() as store:
        done = {r["case_id"] for r in store.rows() if r["status"] != "pending"}
    todo = [c for c in cases if c.case_id not in done and not is_fresh(sd.case_path(c.case_id), c)]
    workers = max(1, min(workers, len(todo)))
    chunks = [[c.to_dict() for c in todo[k::workers]] for k in range(workers)]
    failed: list[tuple[str, str]] = []
    if workers == 1:
        failed = _write_chunk((str(sd.root), chunks[0])) if todo else []
    else:
        import concurrent.futures as cf
        import multiprocessing as mp

        ctx = mp.get_context("spawn")
        with cf.ProcessPoolExecutor(workers, mp_context=ctx) as pool:
            for part in pool.map(_write_chunk, [(str(sd.root), ch) for ch in chunks]):
                failed += part
    return {"written": len(todo) - len(failed), "skipped": len(cases) - len(todo), "failed": failed}


def _write_chunk(args: tuple[str, list[dict[str, Any]]]) -> list[tuple[str, str]]:
    from lptfoam.sweep.generate import GenerationError, write_variant

    root, chunk = args
    sd = SweepDir(root)
    manifest = sd.manifest()
    failed = []
    for d in chunk:
        case = CaseSpec.from_dict(d)
        try:
            write_variant(
                manifest["base"],
                case,
                sd.case_path(case.case_id),
                manifest["name"],
                mesh_dirs(manifest),
            )
        except GenerationError as exc:
            failed.append((case.case_id, str(exc)))
    return failed
