"""Run one case of a sweep: ``python -m lptfoam.sweep.task SWEEP_DIR INDEX``.

The entry point of both backends (a local worker process, a Slurm array task). It takes the
case's lock, writes the case (if needed, from the manifest alone), runs it, computes its
metrics and writes ``status.json`` into the case folder atomically at each stage (running,
then ok / failed / interrupted), and merges the same record into the store unless
``--no-store``. INDEX is the case's index in the manifest or its case id.

Exit codes: 0 ok, 1 the case failed (its diagnosis is recorded), 2 bad arguments or no such
case, 3 another process is working on this case, 130 interrupted (SIGINT/SIGTERM; the case
is recorded as interrupted, so a resumed sweep runs it again).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import socket
import sys
import time
import traceback
from pathlib import Path
from typing import Any

from lptfoam.foam.atomic import write_json_atomic
from lptfoam.foam.casedir import CaseDir
from lptfoam.run.diagnose import DOUBTED_KINDS
from lptfoam.sweep.cases import CaseSpec
from lptfoam.sweep.errors import SweepError
from lptfoam.sweep.generate import GenerationError, is_fresh, write_variant
from lptfoam.sweep.paths import PathError, get_path
from lptfoam.sweep.scenes import build_scene
from lptfoam.sweep.store import Store
from lptfoam.sweep.sweepdir import SweepDir, mesh_dirs

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_BUSY, EXIT_INTERRUPTED = 0, 1, 2, 3, 130
PROGRESS_EVERY = 1.0  # s between progress writes


def _job_id() -> str | None:
    arr, task = os.environ.get("SLURM_ARRAY_JOB_ID"), os.environ.get("SLURM_ARRAY_TASK_ID")
    if arr and task:
        return f"{arr}_{task}"
    return os.environ.get("SLURM_JOB_ID")


def _raise_interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


def find_case(sd: SweepDir, manifest: dict[str, Any], which: str) -> CaseSpec:
    cases = manifest["cases"]
    if which.isdigit():
        i = int(which)
        if not 0 <= i < len(cases):
            raise LookupError(f"index {i} out of range: the sweep has {len(cases)} case(s)")
        return CaseSpec.from_dict(cases[i])
    for c in cases:
        if c["case_id"] == which:
            return CaseSpec.from_dict(c)
    raise LookupError(f"no case {which!r} in {sd.manifest_path}")


class Recorder:
    """Writes the case's status record to status.json and (optionally) the store."""

    def __init__(self, sd: SweepDir, case: CaseSpec, sweep: str, backend: str, store: Store | None):
        self.sd, self.case, self.store = sd, case, store
        self.path = sd.case_path(case.case_id)
        self.record: dict[str, Any] = {
            "sweep": sweep,
            "case_id": case.case_id,
            "index": case.index,
            "params": case.params,
            "n_procs": case.n_procs,
            "case_path": str(self.path),
            "backend": backend,
            "job_id": _job_id(),
            "host": socket.gethostname(),
            "pid": os.getpid(),
            "started": time.time(),
            "status": "running",
        }
        self._last_progress = 0.0

    def write(self, **fields: Any) -> None:
        self.record.update(fields)
        self.record["updated"] = time.time()
        self.path.mkdir(parents=True, exist_ok=True)
        write_json_atomic(CaseDir(self.path).status_file, self.record)
        if self.store is not None:
            self.store.apply(self.record)

    def progress(self, fraction: float) -> None:
        now = time.monotonic()
        if now - self._last_progress < (PROGRESS_EVERY if self.store is not None else 5.0):
            return
        self._last_progress = now
        fraction = max(0.0, min(1.0, fraction))
        if self.store is not None:
            self.store.set_progress(self.case.case_id, self.record["started"], fraction)
        else:  # Slurm: the orchestrator reads the status files
            self.write(progress=fraction)


def case_metrics(
    case_dir: Path, spec: dict[str, Any], params: dict[str, Any], quantities: dict[str, float]
) -> tuple[dict[str, Any], dict[str, str], dict]:
    """The sweep's metrics of a finished case: (values, why some are missing, all metrics)."""
    from lptfoam.report.metrics import compute_metrics, write_metrics
    from lptfoam.results.case_results import load_results
    from lptfoam.sweep import expr as E

    full = compute_metrics(load_results(case_dir))
    write_metrics(full, CaseDir(case_dir).metrics_file)
    values: dict[str, Any] = {}
    errors: dict[str, str] = {}
    ns: dict[str, Any] = {**params, "q": quantities}
    for name, m in spec.get("metrics", {}).items():
        try:
            if m.get("path") is not None:
                from lptfoam.sweep.paths import parse_path

                v = get_path(full, parse_path(m["path"]))
                if isinstance(v, dict):
                    raise PathError(f"{m['path']} is a table, not a value")
            else:
                v = E.evaluate(m["expr"], ns)
        except (PathError, E.ExprError, IndexError, TypeError) as exc:
            errors[name] = str(exc)
            continue
        values[name] = v
        ns[name] = v
    return values, errors, full


def run_task(
    root: str | Path, which: str, *, use_store: bool = True, backend: str = "local"
) -> int:
    from dataclasses import asdict

    sd = SweepDir(root)
    manifest = sd.manifest()
    case = find_case(sd, manifest, which)
    lock = sd.try_case_lock(case.case_id)
    if lock is None:
        print(f"{case.case_id}: another process is working on this case", file=sys.stderr)
        return EXIT_BUSY
    store = Store(sd.store_path) if use_store else None
    spec = manifest.get("spec", {})
    execution = spec.get("execution", {})
    rec = Recorder(sd, case, manifest.get("name", ""), backend, store)
    old_int = signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        try:
            dirs = mesh_dirs(manifest)
            if is_fresh(rec.path, case):  # written ahead (sweep run --generate-only)
                scene, plan = build_scene(manifest["base"], case, mesh_dirs=dirs)
                case_dir = rec.path
            else:
                case_dir, scene, plan = write_variant(
                    manifest["base"], case, rec.path, manifest.get("name", ""), dirs
                )
        except (GenerationError, SweepError) as exc:
            rec.write(status="failed", kind="generation", message=str(exc), finished=time.time())
            print(f"{case.case_id}: generation failed: {exc}", file=sys.stderr)
            return EXIT_FAILED
        quantities = {q.name: q.value for q in plan.quantities.values()}
        rec.write(status="running", progress=0.0, quantities=quantities)
        result = _run(case_dir, case, scene, plan, execution, rec)
        d = result.diagnosis
        # an under-resolved but finished run is a data point of an accuracy study: measured,
        # kept as ok, its kind recorded
        usable = result.ok or d.kind in DOUBTED_KINDS  # given only to runs that finished clean
        fields: dict[str, Any] = {
            "kind": d.kind,
            "message": d.message,
            "diagnosis": asdict(d),
            "wall_time": result.wall_time,
            "solver_time": _solver_time(result),
            "cpu_time": _cpu_time(result),
            "finished": time.time(),
            "progress": 1.0 if usable else None,
        }
        if usable:
            try:
                values, errors, _ = case_metrics(case_dir, spec, case.params, quantities)
            except Exception as exc:  # the run is a result even if a reader fails
                values, errors = {}, {"*": f"metrics failed: {type(exc).__name__}: {exc}"}
            fields.update(metrics=values, metric_errors=errors)
        rec.write(status="ok" if usable else "failed", **fields)
        print(
            f"{case.case_id}: {'ok' if result.ok else d.kind}: {d.message} "
            f"({result.wall_time:.2f} s)"
        )
        return EXIT_OK if usable else EXIT_FAILED
    except KeyboardInterrupt:
        rec.write(
            status="interrupted",
            kind="interrupted",
            finished=time.time(),
            message=f"the task was interrupted ({backend}); a rerun of the sweep runs "
            "this case again",
        )
        return EXIT_INTERRUPTED
    except Exception as exc:
        tb = traceback.format_exc(limit=8)
        rec.write(
            status="failed",
            kind="task_error",
            finished=time.time(),
            message=f"{type(exc).__name__}: {exc}",
            diagnosis={"traceback": tb},
        )
        print(tb, file=sys.stderr)
        return EXIT_FAILED
    finally:
        signal.signal(signal.SIGTERM, old_int)
        if store is not None:
            store.close()
        lock.close()


def _run(
    case_dir: Path, case: CaseSpec, scene: Any, plan: Any, execution: dict[str, Any], rec: Recorder
) -> Any:
    import inspect

    from lptfoam.foam.dictionary import read_control
    from lptfoam.run.runner import run_case

    control = read_control(case_dir)
    end = float(control.get("endTime", 1.0)) or 1.0
    context: dict[str, Any] = {}
    for key, get in (
        ("tau_p", lambda: plan.q("response_time")),
        ("delta_t", lambda: plan["time_step"]),
        ("integration", lambda: plan["integration"]),
    ):
        with contextlib.suppress(KeyError):
            context[key] = get()
    alpha_packed = plan["alpha_packed"] if plan.get("packing", "none") != "none" else None
    timeout = execution.get("timeout") or scene.run.timeout
    kwargs: dict[str, Any] = {}
    if "n_procs" in inspect.signature(run_case).parameters:
        kwargs["n_procs"] = case.n_procs

    def on_step(parser: Any) -> None:
        if parser.current_time is not None:
            rec.progress(float(parser.current_time) / end)

    return run_case(
        case_dir,
        timeout=timeout,
        stall_timeout=execution.get("stall_timeout", 300.0),
        progress=on_step,
        context=context,
        alpha_packed=alpha_packed,
        **kwargs,
    )


def _solver_time(result: Any) -> float | None:
    for step in result.steps:
        if step.name.startswith(result.solver) and result.solver:
            return float(step.wall_time)
    return None


def _cpu_time(result: Any) -> float | None:
    """The solver's own ExecutionTime at its last step (CPU seconds; load-independent)."""
    summary = result.summary
    records = getattr(summary, "records", None) or []
    for r in reversed(records):
        t = getattr(r, "execution_time", None)
        if t is not None:
            return float(t)
    return None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m lptfoam.sweep.task",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("sweep_dir", help="the sweep folder (or its results.sqlite / sweep.json)")
    ap.add_argument("index", help="case index in the manifest, or case id")
    ap.add_argument(
        "--no-store",
        action="store_true",
        help="write only status.json (Slurm tasks: the orchestrator ingests it)",
    )
    ap.add_argument("--backend", default="local", choices=("local", "slurm"))
    args = ap.parse_args(argv)
    os.environ.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    try:
        return run_task(
            args.sweep_dir, args.index, use_store=not args.no_store, backend=args.backend
        )
    except (LookupError, FileNotFoundError) as exc:
        print(f"lptfoam.sweep.task: {exc}", file=sys.stderr)
        return EXIT_USAGE


if __name__ == "__main__":
    sys.exit(main())
