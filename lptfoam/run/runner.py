"""Run an OpenFOAM case step by step: own log per step, live progress, timeout, stall detection."""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import queue
import shutil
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
    for key in ("application", "endTime", "deltaT", "startTime", "startFrom"):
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
    on_interrupt: Callable[[subprocess.Popen[str]], None] | None = None,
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
            if on_interrupt is not None:
                on_interrupt(proc)
            else:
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


class CaseHasResults(RuntimeError):
    """The case already holds results; the caller must choose to resume or regenerate."""


def _time_dirs(case: Path) -> list[tuple[float, str]]:
    out = []
    for p in case.iterdir():
        if not p.is_dir():
            continue
        try:
            out.append((float(p.name), p.name))
        except ValueError:
            continue
    return sorted(out)


def _incomplete_times(case: Path) -> list[str]:
    """Written times whose file set is smaller than the previous written time's.

    A solver killed while writing leaves a time folder with only some of its files; resuming
    from it would lose the cloud or a field.
    """
    times = _time_dirs(case)
    bad = []
    for (_, prev), (_, cur) in zip(times[1:-1], times[2:], strict=False):
        prev_files = {p.relative_to(case / prev) for p in (case / prev).rglob("*") if p.is_file()}
        cur_files = {p.relative_to(case / cur) for p in (case / cur).rglob("*") if p.is_file()}
        if not prev_files <= cur_files:
            bad.append(cur)
    return bad


def quarantine_incomplete(case: Path) -> list[str]:
    """Move incomplete time folders to ``.lptfoam-incomplete/`` (kept, never deleted)."""
    moved = []
    for name in _incomplete_times(case):
        dest = case / ".lptfoam-incomplete" / name
        dest.parent.mkdir(exist_ok=True)
        if dest.exists():
            shutil.rmtree(dest)
        shutil.move(str(case / name), dest)
        moved.append(name)
    return moved


def _set_control(case: Path, **entries: Any) -> None:
    from foamlib import FoamFile

    cd = FoamFile(case / "system" / "controlDict")
    with cd:
        for k, v in entries.items():
            cd[k] = v


def _graceful_stop(case: Path) -> Callable[[subprocess.Popen[str]], None]:
    """On Ctrl-C: ask the solver to write the current time and stop (stopAt writeNow)."""

    def stop(proc: subprocess.Popen[str]) -> None:
        _set_control(case, stopAt="writeNow")
        try:
            proc.wait(timeout=120)
        except (subprocess.TimeoutExpired, KeyboardInterrupt):
            _stop(proc)
        finally:
            _set_control(case, stopAt="endTime")

    return stop


def run_case(
    case: str | Path,
    *,
    of: OpenFOAM | None = None,
    timeout: float | None = None,
    stall_timeout: float | None = 300.0,
    progress: ProgressCallback | None = None,
    context: dict[str, Any] | None = None,
    alpha_packed: float | None = None,
    n_procs: int = 1,
    resume: bool = False,
) -> RunResult:
    """Mesh (if needed) and solve ``case``, serial or on ``n_procs`` MPI ranks.

    ``resume`` continues from the latest complete written time (incomplete ones are moved to
    ``.lptfoam-incomplete/``). Without it, a case that already has results beyond its start
    time is refused (:class:`CaseHasResults`) rather than silently continued or overwritten.
    The outcome is diagnosed and written to ``lptfoam-run.json``.
    """
    case = Path(case).resolve()
    of = of or find_openfoam()
    check_supported(of)
    env = of.env()
    control = read_control(case)
    solver = str(control.get("application", ""))
    end_time = float(control["endTime"]) if "endTime" in control else None
    t0 = time.monotonic()
    steps: list[StepResult] = []
    parallel = n_procs > 1

    times = _time_dirs(case)
    proc_times = _time_dirs(case / "processor0") if (case / "processor0").is_dir() else []
    written = [t for t in (proc_times if parallel else times) if t[0] > 0]
    if written and not resume:
        raise CaseHasResults(
            f"{case} already has results up to t = {written[-1][1]}: resume them with --resume, "
            "or regenerate the case (lptfoam run SCENE --force)"
        )
    if resume:
        quarantine_incomplete(case)
        if parallel:
            for pdir in sorted(case.glob("processor*")):
                quarantine_incomplete(pdir)
        if str(control.get("startFrom", "latestTime")) != "latestTime":
            _set_control(case, startFrom="latestTime")

    def failed(step: StepResult) -> RunResult:
        summary = parse_log(Path(step.log))
        diag = diagnose(step.returncode, summary, timed_out=step.timed_out)
        return _finish(case, solver, steps, diag, t0, summary)

    if not (case / "constant" / "polyMesh" / "faces").exists():
        steps.append(run_step("blockMesh", ["blockMesh"], case, env, timeout=600))
        if steps[-1].returncode != 0:
            return failed(steps[-1])
    command = [solver]
    if parallel:
        _ensure_decomposition(case, n_procs)
        if not (resume and proc_times):
            steps.append(run_step("decomposePar", ["decomposePar", "-force"], case, env,
                                  timeout=600))  # fmt: skip
            if steps[-1].returncode != 0:
                return failed(steps[-1])
        mpirun = ["mpirun", "--allow-run-as-root", "-np", str(n_procs)]
        if n_procs > (os.cpu_count() or 1):
            mpirun.append("--oversubscribe")
        command = [*mpirun, solver, "-parallel"]

    parser = LogParser()

    def on_line(line: str) -> None:
        rec = parser.feed(line)
        if rec is not None and progress is not None:
            progress(parser)

    log_name = solver if not resume else f"{solver}.resume{_next_resume_index(case, solver)}"
    try:
        step = run_step(log_name, command, case, env, timeout=timeout,
                        stall_timeout=stall_timeout, on_line=on_line,
                        on_interrupt=_graceful_stop(case))  # fmt: skip
    except KeyboardInterrupt:
        last = parser.current_time
        diag = Diagnosis(
            ok=False, kind="interrupted",
            message=f"stopped by the user at Time = {last}; the current time was written",
            cause="Ctrl-C", suggestion="continue with: lptfoam run CASE --resume",
        )  # fmt: skip
        _finish(case, solver, steps, diag, t0, parser.finish())
        raise
    steps.append(step)
    summary = parser.finish()
    if parallel and (case / "processor0").is_dir():
        steps.append(run_step("reconstructPar", ["reconstructPar", "-newTimes"], case, env,
                              timeout=1800))  # fmt: skip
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
    if parallel and steps[-1].name == "reconstructPar" and steps[-1].returncode != 0 and diag.ok:
        diag = dataclasses.replace(
            diag, ok=False, kind="fatal_error",
            message=f"reconstructPar failed (exit {steps[-1].returncode}); see log.reconstructPar",
        )  # fmt: skip
    return _finish(case, solver, steps, diag, t0, summary)


def _next_resume_index(case: Path, solver: str) -> int:
    k = 1
    while (case / f"log.{solver}.resume{k}").exists():
        k += 1
    return k


def _ensure_decomposition(case: Path, n_procs: int) -> None:
    """Write (or fix) system/decomposeParDict for ``n_procs`` subdomains, method simple.

    scotch, metis and kahip are stubs in Debian's v1912, so only simple/hierarchical work.
    """
    from foamlib import FoamFile

    path = case / "system" / "decomposeParDict"
    if path.exists():
        d = FoamFile(path)
        if d.get("numberOfSubdomains") == n_procs and d.get("method") in ("simple", "hierarchical"):
            return
    from lptfoam.case.context import _split
    from lptfoam.results.mesh import read_mesh

    cells = (n_procs, 1, 1)
    try:
        mesh = read_mesh(case)
        extent = mesh.points.max(axis=0) - mesh.points.min(axis=0)
        cells = tuple(int(max(1, round(e / extent.max() * 100))) for e in extent)  # type: ignore
    except Exception:  # no readable mesh yet: split along x
        pass
    split = _split(n_procs, cells)  # type: ignore[arg-type]
    from lptfoam.case.render import render

    path.write_text(render("system/decomposeParDict.j2",
                           decomposition={"n": n_procs, "split": split}))  # fmt: skip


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
