"""A long-lived local worker: ``python -m lptfoam.sweep.worker SWEEP_DIR``.

It imports lptfoam once and then runs case after case: it reads a case index per line on stdin,
runs :func:`lptfoam.sweep.task.run_task` with the case's output going to ``logs/CASE_ID.log``,
and answers ``done INDEX EXIT_CODE`` on stdout. It ends at the end of its input, so a worker
whose orchestrator died finishes (and records) the case it holds, then exits.

The solver of each case is its own process, so a diverging or crashing solver never takes the
worker down; if the worker itself dies, the orchestrator records the case as failed and starts a
new worker.
"""

from __future__ import annotations

import contextlib
import os
import sys


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m lptfoam.sweep.worker SWEEP_DIR", file=sys.stderr)
        return 2
    os.environ.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    from lptfoam.sweep.sweepdir import SweepDir
    from lptfoam.sweep.task import find_case, run_task

    sd = SweepDir(args[0])
    answer = os.fdopen(os.dup(1), "w", buffering=1)
    saved = os.dup(1), os.dup(2)
    for line in sys.stdin:
        which = line.strip()
        if not which:
            continue
        rc = 2
        try:
            case = find_case(sd, sd.manifest(), which)
            sd.logs_dir.mkdir(parents=True, exist_ok=True)
            with open(sd.logs_dir / f"{case.case_id}.log", "ab") as log:
                sys.stdout.flush()
                sys.stderr.flush()
                os.dup2(log.fileno(), 1)
                os.dup2(log.fileno(), 2)
                try:
                    rc = run_task(sd.root, which)
                finally:
                    sys.stdout.flush()
                    sys.stderr.flush()
                    os.dup2(saved[0], 1)
                    os.dup2(saved[1], 2)
        except KeyboardInterrupt:
            rc = 130
        except Exception as exc:  # a bad index or manifest: report and go on
            print(f"lptfoam.sweep.worker: {which}: {type(exc).__name__}: {exc}", file=sys.stderr)
        try:
            answer.write(f"done {which} {rc}\n")
            answer.flush()
        except (BrokenPipeError, OSError):  # the orchestrator is gone: the case is recorded
            with contextlib.suppress(OSError):
                os.close(answer.fileno())
            return 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
