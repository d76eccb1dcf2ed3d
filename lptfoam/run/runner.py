"""Run an OpenFOAM case step by step: own log per step, live progress, timeout, stall detection."""

from __future__ import annotations

import contextlib
import json
import os
import queue
import signal
import subprocess
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from lptfoam.run.diagnose import Diagnosis, diagnose
from lptfoam.run.logparse import LogParser, LogSummary, parse_log, write_series_json
from lptfoam.run.openfoam import OpenFOAM, check_supported, find_openfoam

RUN_FILE = "lptfoam-run.json"
SERIES_FILE = "lptfoam-series.json"

ProgressCallback = Callable[[LogParser], None]


@dataclass
class StepResult:
    """One utility or solver invocation."""

    name: str
    command: list[str]
    returncode: int | None
    log: str
    wall_time: float
    timed_out: bool = False
    stalled: bool = False
    interrupted: bool = False


@dataclass
class RunResult:
    """The outcome of running a case."""

    case: str
    solver: str
    steps: list[StepResult]
    diagnosis: Diagnosis
    wall_time: float
    summary: LogSummary | None = field(default=None, repr=False)

    @property
    def ok(self) -> bool:
        return self.diagnosis.ok

    def to_dict(self) -> dict[str, Any]:
        return {
            "case": self.case,
            "solver": self.solver,
            "ok": self.ok,
            "wall_time": self.wall_time,
            "steps": [asdict(s) for s in self.steps],
            "diagnosis": asdict(self.diagnosis),
        }


def read_control(case: Path) -> dict[str, Any]:
    """``application``, ``endTime``, ``deltaT`` of a case's controlDict (via foamlib)."""
    from foamlib import FoamFile

    cd = FoamFile(case / "system" / "controlDict")
    out: dict[str, Any] = {}
    for key in ("application", "endTime", "deltaT", "startTime"):
        with contextlib.suppress(KeyError):
            out[key] = cd[key]
    return out


def run_step(
    name: str,
    command: Sequence[str],
    case: Path,
    env: dict[str, str],
    *,
    timeout: float | None = None,
    stall_timeout: float | None = None,
    on_line: Callable[[str], None] | None = None,
) -> StepResult:
    """Run ``command`` in ``case``; stdout+stderr go to ``case/log.<name>``."""
    log_path = case / f"log.{name}"
    env = dict(env, PWD=str(case))
    t0 = time.monotonic()
    lines: queue.Queue[str | None] = queue.Queue()
    timed_out = stalled = interrupted = False
    with open(log_path, "w", encoding="utf-8", errors="replace") as log:
        proc = subprocess.Popen(
            list(command),
            cwd=case,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            text=True,
            errors="replace",
            bufsize=1,
            start_new_session=True,
        )

        def pump() -> None:
            assert proc.stdout is not None
            for line in proc.stdout:
                lines.put(line)
            lines.put(None)

        reader = threading.Thread(target=pump, daemon=True)
        reader.start()
        last_output = time.monotonic()
        try:
            while True:
                try:
                    line = lines.get(timeout=0.25)
                except queue.Empty:
                    line = ""
                if line is None:
                    break
                now = time.monotonic()
                if line:
                    last_output = now
                    log.write(line)
                    if on_line is not None:
                        on_line(line.rstrip("\n"))
                if timeout is not None and now - t0 > timeout:
                    timed_out = True
                    _stop(proc)
                    break
                if stall_timeout is not None and now - last_output > stall_timeout:
                    stalled = True
                    _stop(proc)
                    break
        except KeyboardInterrupt:
            interrupted = True
            _stop(proc)
            raise
        finally:
            proc.wait()
            reader.join(timeout=5)
            while True:  # drain what the reader still holds
                try:
                    rest = lines.get_nowait()
                except queue.Empty:
                    break
                if rest:
                    log.write(rest)
                    if on_line is not None:
                        on_line(rest.rstrip("\n"))
            log.flush()
            if interrupted:
                log.write("\n[lptfoam] interrupted by the user\n")
    return StepResult(
        name, list(command), proc.returncode, str(log_path), time.monotonic() - t0,
        timed_out, stalled, interrupted,
    )  # fmt: skip


def _stop(proc: subprocess.Popen[str]) -> None:
    """SIGTERM the process group, then SIGKILL if it does not exit within 10 s."""
    try:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=10)
    except (ProcessLookupError, subprocess.TimeoutExpired):
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)


def run_case(
    case: str | Path,
    *,
    of: OpenFOAM | None = None,
    timeout: float | None = None,
    stall_timeout: float | None = 300.0,
    progress: ProgressCallback | None = None,
    context: dict[str, Any] | None = None,
    alpha_packed: float | None = None,
) -> RunResult:
    """Mesh (if needed) and solve ``case``; diagnose the outcome; persist run facts."""
    case = Path(case).resolve()
    of = of or find_openfoam()
    check_supported(of)
    env = of.env()
    control = read_control(case)
    solver = str(control.get("application", ""))
    end_time = float(control["endTime"]) if "endTime" in control else None
    t0 = time.monotonic()
    steps: list[StepResult] = []

    if not (case / "constant" / "polyMesh" / "faces").exists():
        step = run_step("blockMesh", ["blockMesh"], case, env, timeout=600)
        steps.append(step)
        if step.returncode != 0:
            summary = parse_log(Path(step.log))
            diag = diagnose(step.returncode, summary, timed_out=step.timed_out)
            return _finish(case, solver, steps, diag, t0, summary)

    parser = LogParser()

    def on_line(line: str) -> None:
        rec = parser.feed(line)
        if rec is not None and progress is not None:
            progress(parser)

    step = run_step(solver, [solver], case, env, timeout=timeout, stall_timeout=stall_timeout,
                    on_line=on_line)  # fmt: skip
    steps.append(step)
    summary = parser.finish()
    ctx = dict(context or {})
    diag = diagnose(
        step.returncode,
        summary,
        timed_out=step.timed_out,
        stalled=step.stalled,
        end_time=end_time,
        alpha_packed=alpha_packed,
        context=ctx,
    )
    return _finish(case, solver, steps, diag, t0, summary)


def _finish(
    case: Path,
    solver: str,
    steps: list[StepResult],
    diag: Diagnosis,
    t0: float,
    summary: LogSummary | None,
) -> RunResult:
    result = RunResult(str(case), solver, steps, diag, time.monotonic() - t0, summary)
    (case / RUN_FILE).write_text(json.dumps(result.to_dict(), indent=2, default=str))
    if summary is not None:
        write_series_json(case / SERIES_FILE, summary)
    return result
