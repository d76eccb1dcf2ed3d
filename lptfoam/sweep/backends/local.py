"""Local backend: run the cases of a sweep on this machine, several at once.

Cases run in long-lived worker processes (``python -m lptfoam.sweep.worker``, each in its own
session, importing lptfoam once), one case per worker at a time, each case's solver a process
of its own: a case that diverges, crashes or hangs never touches the others, and a worker that
dies is replaced (its case is recorded as failed). As many cases run at once as the cores allow
given each case's ``n_procs`` (a 2-rank case takes 2 of the cores).

Resuming: finished cases (ok, and failed unless ``retry_failed``) are skipped. A case left
"running" by an orchestrator that died is rerun, unless its worker still runs (it holds the
case's lock): then the orchestrator waits for that worker and takes its result.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from typing import Any

from lptfoam.sweep.backends.base import Backend, RunPlan, task_env
from lptfoam.sweep.cases import CaseSpec
from lptfoam.sweep.store import Store
from lptfoam.sweep.sweepdir import SweepDir, is_final, remove_stale_staging
from lptfoam.sweep.view import SweepView

POLL = 0.2  # s


class LocalBackend(Backend):
    """Worker processes on this machine, as many cases at once as ``cores`` allow."""

    name = "local"

    def __init__(self, sd: SweepDir, *, cores: int | None = None, python: str | None = None):
        super().__init__(sd)
        self.cores = cores or os.cpu_count() or 1
        self.python = python

    def check(self, cases: list[CaseSpec]) -> None:
        too_big = [c for c in cases if c.n_procs > self.cores]
        if too_big:
            raise ValueError(
                f"{too_big[0].describe()} needs n_procs = {too_big[0].n_procs} but only "
                f"{self.cores} core(s) are available (--cores)"
            )

    def preview(self, plan: RunPlan) -> str:
        total = len(plan.todo) + len(plan.wait) + sum(plan.skipped.values())
        lines = [
            f"{total} case(s); would run {len(plan.todo)}, wait for {len(plan.wait)}; "
            f"skip {plan.skipped or 'none'}"
        ]
        lines += [f"  {c.describe()} -> {self.sd.case_path(c.case_id)}" for c in plan.todo]
        return "\n".join(lines)

    def execute(self, store: Store, plan: RunPlan, view: SweepView) -> None:
        remove_stale_staging(self.sd)
        # anything still marked running/queued without a live worker was interrupted
        store.mark([c.case_id for c in plan.todo], "pending", progress=None)
        view.total = len(plan.todo) + len(plan.wait)
        with view:
            for note in plan.skip_notes():
                view.message(note)
            if plan.wait:
                view.message(
                    f"waiting for {len(plan.wait)} case(s) still running from an earlier run"
                )
            _loop(self.sd, store, plan, self.cores, view, self.python)


class _Worker:
    """A ``python -m lptfoam.sweep.worker`` process (own session: Ctrl-C and the death of the
    orchestrator do not reach it) and the case it is running."""

    def __init__(self, sd: SweepDir, env: dict[str, str], python: str | None):
        with open(sd.logs_dir / "workers.log", "ab") as err:  # a worker's own trouble
            self.proc = subprocess.Popen(
                [python or sys.executable, "-m", "lptfoam.sweep.worker", str(sd.root)],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err,
                env=env, cwd=sd.root, start_new_session=True, text=True, bufsize=1,
            )  # fmt: skip
        self.case: CaseSpec | None = None
        self.started = 0.0
        self.buf = ""

    def give(self, case: CaseSpec) -> None:
        self.case, self.started = case, time.time()
        assert self.proc.stdin is not None
        self.proc.stdin.write(f"{case.index}\n")
        self.proc.stdin.flush()

    def answers(self) -> list[int]:
        """Exit codes of the cases this worker finished since the last call."""
        assert self.proc.stdout is not None
        out: list[int] = []
        try:
            chunk = os.read(self.proc.stdout.fileno(), 65536).decode()
        except BlockingIOError:
            return out
        self.buf += chunk
        while "\n" in self.buf:
            line, self.buf = self.buf.split("\n", 1)
            parts = line.split()
            if len(parts) == 3 and parts[0] == "done":
                out.append(int(parts[2]))
        return out

    def close(self) -> None:
        with contextlib.suppress(OSError):
            if self.proc.stdin is not None:
                self.proc.stdin.close()


def _loop(
    sd: SweepDir, store: Store, plan: RunPlan, cores: int, view: SweepView, python: str | None
) -> None:
    import selectors

    pending = list(plan.todo)
    waiting = list(plan.wait)
    workers: list[_Worker] = []
    sel = selectors.DefaultSelector()
    todo_ids = {c.case_id for c in [*plan.todo, *plan.wait]}
    sd.logs_dir.mkdir(parents=True, exist_ok=True)
    env = task_env()
    last_view = 0.0
    deaths = 0

    def finished(w: _Worker, rc: int | None) -> None:
        case, w.case = w.case, None
        assert case is not None
        if rc == 3:  # the case's lock is held by a worker we did not start
            waiting.append(case)
            return
        row = _settle(sd, store, case, rc, w.started)
        if row is not None and row["status"] in ("ok", "failed"):
            view.finished(row)
        elif row is not None and row["status"] == "pending":
            pending.append(case)  # interrupted without our asking: run it again

    try:
        while pending or waiting or any(w.case for w in workers):
            free = cores - sum(w.case.n_procs for w in workers if w.case is not None)
            i = 0
            while i < len(pending) and free > 0:  # first fit: a smaller case may go first
                case = pending[i]
                if case.n_procs > free:
                    i += 1
                    continue
                idle = next((w for w in workers if w.case is None), None)
                if idle is None:
                    idle = _Worker(sd, env, python)
                    os.set_blocking(idle.proc.stdout.fileno(), False)  # type: ignore[union-attr]
                    sel.register(idle.proc.stdout, selectors.EVENT_READ, idle)  # type: ignore[arg-type]
                    workers.append(idle)
                pending.pop(i)
                try:
                    idle.give(case)
                except (BrokenPipeError, OSError):  # the worker died idle: replace it
                    pending.insert(i, case)
                    idle.case = None
                    sel.unregister(idle.proc.stdout)  # type: ignore[arg-type]
                    workers.remove(idle)
                    deaths += 1
                    if deaths > 3 * cores:
                        raise RuntimeError(
                            f"local workers keep dying; see {sd.logs_dir / 'workers.log'}"
                        ) from None
                    continue
                free -= case.n_procs
            for key, _ in sel.select(timeout=POLL):
                w = key.data
                for rc in w.answers():
                    if w.case is not None:
                        finished(w, rc)
            for w in list(workers):  # a worker that died while holding a case
                if w.proc.poll() is not None:
                    sel.unregister(w.proc.stdout)  # type: ignore[arg-type]
                    workers.remove(w)
                    deaths += 1
                    for rc in w.answers():
                        if w.case is not None:
                            finished(w, rc)
                    if w.case is not None:
                        finished(w, w.proc.returncode)
            for case in list(waiting):
                if sd.case_locked(case.case_id):
                    continue
                waiting.remove(case)
                collect_one(sd, store, case)
                row = store.row(case.case_id)
                if row is not None and row["status"] in ("ok", "failed"):
                    view.finished(row)
                else:
                    pending.append(case)
            if not workers:  # only waiting for others: select() had nothing to wait on
                time.sleep(POLL)
            now = time.monotonic()
            if now - last_view > 0.5:
                view.update(store.rows(), todo_ids)
                last_view = now
    except KeyboardInterrupt:
        busy = [w for w in workers if w.case is not None]
        view.message(
            f"interrupted: stopping {len(busy)} running case(s) (they are recorded "
            "as interrupted and run again on the next `lptfoam sweep run`)"
        )
        _stop_all(workers)
        for w in busy:
            _settle(sd, store, w.case, w.proc.returncode, w.started)  # type: ignore[arg-type]
        raise
    finally:
        for w in workers:
            w.close()
        for w in workers:
            try:
                w.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(w.proc.pid, signal.SIGKILL)
        sel.close()


def collect_one(sd: SweepDir, store: Store, case: CaseSpec) -> dict[str, Any] | None:
    rec = sd.read_status(case.case_id)
    if rec is not None:
        store.apply(rec)
    return rec


def _settle(
    sd: SweepDir, store: Store, case: CaseSpec, rc: int | None, started: float
) -> dict[str, Any] | None:
    """After a worker exits: take its status file; record a failure if it left none."""
    rec = collect_one(sd, store, case)
    settled = rec is not None and (is_final(rec) or rec.get("status") == "interrupted")
    if settled and rec.get("started", 0) >= started - 1:  # type: ignore[union-attr]
        return store.row(case.case_id)
    log = sd.logs_dir / f"{case.case_id}.log"
    tail = ""
    with contextlib.suppress(OSError):
        tail = " | ".join(log.read_text(errors="replace").strip().splitlines()[-5:])
    now = time.time()
    store.apply(
        {
            "case_id": case.case_id,
            "index": case.index,
            "params": case.params,
            "n_procs": case.n_procs,
            "case_path": str(sd.case_path(case.case_id)),
            "status": "failed",
            "kind": "task_error",
            "backend": "local",
            "message": f"the worker exited with code {rc} without a result; log {log}: {tail} "
            f"(workers: {sd.logs_dir / 'workers.log'})",
            "started": max(started, float((rec or {}).get("started") or 0)),
            "finished": now,
            "updated": now,
        }
    )
    return store.row(case.case_id)


def _stop_all(workers: list[_Worker], grace: float = 30.0) -> None:
    """SIGINT each worker (it stops its solver and records its case as interrupted)."""
    for w in workers:
        with contextlib.suppress(ProcessLookupError):
            os.kill(w.proc.pid, signal.SIGINT)
        w.close()
    deadline = time.monotonic() + grace
    for w in workers:
        try:
            w.proc.wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(w.proc.pid, signal.SIGKILL)
            w.proc.wait()
