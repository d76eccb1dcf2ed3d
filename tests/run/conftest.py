"""Real OpenFOAM v1912 logs for the log parser / diagnosis tests.

Every fixture runs a short case once per session (copies of the shipped lagrangian tutorials,
endTime cut to a few steps) and returns a ``Run`` with the merged stdout+stderr log, the return
code and the case directory.  All runs have a wall-clock timeout.
"""

from __future__ import annotations

import re
import shutil
import signal
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

from lptfoam.run.logparse import LogParser, LogSummary, parse_log


@dataclass
class Run:
    case: Path
    returncode: int | None
    log: Path  # merged stdout+stderr (or stdout only when ``err`` is set)
    err: Path | None = None
    summary: LogSummary | None = None

    @property
    def text(self) -> str:
        return self.log.read_text(errors="replace")


def _set(path: Path, key: str, value: str) -> None:
    """Set ``key value;`` at the start of a line of an OpenFOAM dictionary."""
    s = path.read_text()
    s, n = re.subn(rf"(?m)^{re.escape(key)}\s+[^;]*;", f"{key} {value};", s)
    assert n == 1, (path, key)
    path.write_text(s)


def _control(case: Path, **kv: str) -> None:
    for k, v in kv.items():
        _set(case / "system" / "controlDict", k, v)


def _env(of_env: dict[str, str], case: Path, **extra: str) -> dict[str, str]:
    env = dict(of_env)
    env["PWD"] = str(case)
    env.update(extra)
    return env


def _util(cmd: list[str], case: Path, env: dict[str, str], timeout: float = 60) -> None:
    p = subprocess.run(
        cmd, cwd=case, env=_env(env, case), capture_output=True, text=True, timeout=timeout
    )
    assert p.returncode == 0, f"{cmd} failed in {case}:\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}"


def _solve(
    cmd: list[str],
    case: Path,
    env: dict[str, str],
    *,
    timeout: float = 30,
    split: bool = False,
    **extra_env: str,
) -> Run:
    log = case / "log.solver"
    err = case / "log.stderr" if split else None
    with open(log, "w") as out:
        errf = open(err, "w") if err else subprocess.STDOUT  # noqa: SIM115
        try:
            p = subprocess.run(
                cmd,
                cwd=case,
                env=_env(env, case, **extra_env),
                stdout=out,
                stderr=errf,
                timeout=timeout,
            )
        finally:
            if err:
                errf.close()  # type: ignore[union-attr]
    run = Run(case=case, returncode=p.returncode, log=log, err=err)
    run.summary = parse_log(log, stderr=err)
    return run


def _copy(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst)
    for p in dst.glob("log.*"):
        p.unlink()
    return dst


# ---------------------------------------------------------------------------------------------
# meshed bases


@pytest.fixture(scope="session")
def column_base(tmp_path_factory, tutorials, of_env) -> Path:
    case = _copy(tutorials / "MPPICFoam" / "column", tmp_path_factory.mktemp("base") / "column")
    _util(["blockMesh"], case, of_env)
    return case


def _column(tmp_path_factory, column_base: Path, name: str) -> Path:
    return _copy(column_base, tmp_path_factory.mktemp(name) / "column")


# ---------------------------------------------------------------------------------------------
# runs


@pytest.fixture(scope="session")
def column_ok(tmp_path_factory, column_base, of_env) -> Run:
    """MPPICFoam column, 10 steps of 2e-4 s: success."""
    case = _column(tmp_path_factory, column_base, "ok")
    _control(case, endTime="0.002", writeInterval="0.002")
    return _solve(["MPPICFoam"], case, of_env)


@pytest.fixture(scope="session")
def column_fpe(tmp_path_factory, column_base, of_env) -> Run:
    """deltaT 0.1: SIGFPE in the first step (implicit packing solve), rc 136."""
    case = _column(tmp_path_factory, column_base, "fpe")
    _control(case, endTime="1", deltaT="0.1", writeInterval="1")
    return _solve(["MPPICFoam"], case, of_env)


@pytest.fixture(scope="session")
def column_nan(tmp_path_factory, column_base, of_env) -> Run:
    """deltaT 0.1 with FOAM_SIGFPE=false: NaN residuals but rc 0 and End."""
    case = _column(tmp_path_factory, column_base, "nan")
    _control(case, endTime="0.3", deltaT="0.1", writeInterval="1")
    return _solve(["MPPICFoam"], case, of_env, FOAM_SIGFPE="false")


@pytest.fixture(scope="session")
def column_bad_dict(tmp_path_factory, column_base, of_env) -> Run:
    """Bogus patchInteractionModel: FOAM FATAL IO ERROR, rc 134; stdout/stderr kept apart."""
    case = _column(tmp_path_factory, column_base, "baddict")
    _control(case, endTime="0.002")
    p = case / "constant" / "kinematicCloudProperties"
    s = p.read_text()
    s, n = re.subn(r"patchInteractionModel\s+localInteraction;", "patchInteractionModel bogus;", s)
    assert n == 1
    p.write_text(s)
    return _solve(["MPPICFoam"], case, of_env, split=True)


@pytest.fixture(scope="session")
def column_missing_file(tmp_path_factory, column_base, of_env) -> Run:
    """constant/g deleted: FOAM FATAL ERROR, rc 1."""
    case = _column(tmp_path_factory, column_base, "missing")
    (case / "constant" / "g").unlink()
    return _solve(["MPPICFoam"], case, of_env)


@pytest.fixture(scope="session")
def column_escape(tmp_path_factory, column_base, of_env) -> Run:
    """Bottom patch 'escape' (parcels leave from t=0.007) + bogus writeFormat (a FOAM Warning)."""
    case = _column(tmp_path_factory, column_base, "escape")
    _control(case, endTime="0.01", writeInterval="0.01", writeFormat="bogus")
    p = case / "constant" / "kinematicCloudProperties"
    s = p.read_text()
    s, n = re.subn(r"(bottom\s*\{\s*)type\s+rebound;\s*e\s+1;\s*mu\s+0;", r"\1type escape;", s)
    assert n == 1
    p.write_text(s)
    return _solve(["MPPICFoam"], case, of_env)


@pytest.fixture(scope="session")
def column_timeout(tmp_path_factory, column_base, of_env) -> Run:
    """deltaT 0.05 hangs in the cloud step of the 2nd step; coreutils timeout -> rc 124."""
    case = _column(tmp_path_factory, column_base, "hang")
    _control(case, endTime="1", deltaT="0.05", writeInterval="1")
    return _solve(["timeout", "3", "MPPICFoam"], case, of_env, timeout=20)


@pytest.fixture(scope="session")
def column_killed(tmp_path_factory, column_base, of_env) -> Run:
    """Live parsing of a running solver, SIGKILLed after 3 completed steps."""
    case = _column(tmp_path_factory, column_base, "killed")
    _control(case, endTime="1", writeInterval="1")
    log = case / "log.solver"
    parser = LogParser()
    live: list[tuple[int, float]] = []
    with open(log, "w") as fh:
        proc = subprocess.Popen(
            ["MPPICFoam"],
            cwd=case,
            env=_env(of_env, case),
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        deadline = time.monotonic() + 20
        try:
            assert proc.stdout is not None
            for line in proc.stdout:
                fh.write(line)
                rec = parser.feed(line)
                if rec is not None:
                    live.append((rec.index, rec.time))
                    if len(live) == 3:
                        proc.send_signal(signal.SIGKILL)
                        break
                if time.monotonic() > deadline:
                    break
            fh.write(proc.stdout.read())  # whatever was buffered before the kill
        finally:
            if proc.poll() is None:
                proc.kill()
            proc.wait(timeout=10)
    run = Run(case=case, returncode=proc.returncode, log=log)
    run.summary = parser.finish()
    run.live = live  # type: ignore[attr-defined]
    return run


@pytest.fixture(scope="session")
def injection_channel(tmp_path_factory, tutorials, of_env) -> Run:
    """MPPICFoam injectionChannel as shipped: Courant 0.33 -> 1e85, SIGFPE at t=4e-4."""
    case = _copy(tutorials / "MPPICFoam" / "injectionChannel", tmp_path_factory.mktemp("ic") / "ic")
    _util(["blockMesh"], case, of_env)
    _control(case, endTime="0.002")
    return _solve(["MPPICFoam"], case, of_env, timeout=30)


def _decomposed(tmp_path_factory, column_base, of_env, name: str) -> Path:
    case = _column(tmp_path_factory, column_base, name)
    (case / "system" / "decomposeParDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n"
        "numberOfSubdomains 2;\nmethod simple;\ncoeffs { n (1 1 2); }\n"
    )
    _control(case, endTime="0.002", writeInterval="0.002")
    return case


_MPI = ["mpirun", "--allow-run-as-root", "-np", "2", "MPPICFoam", "-parallel"]


@pytest.fixture(scope="session")
def parallel_ok(tmp_path_factory, column_base, of_env) -> Run:
    case = _decomposed(tmp_path_factory, column_base, of_env, "par")
    _util(["decomposePar"], case, of_env)
    return _solve(_MPI, case, of_env, timeout=60)


@pytest.fixture(scope="session")
def parallel_bad_dict(tmp_path_factory, column_base, of_env) -> Run:
    """Both ranks print the FATAL IO ERROR with '[0] ' / '[1] ' prefixes; mpirun rc 1."""
    case = _decomposed(tmp_path_factory, column_base, of_env, "parbad")
    _util(["decomposePar"], case, of_env)
    p = case / "constant" / "kinematicCloudProperties"
    s = p.read_text().replace("patchInteractionModel localInteraction;", "patchInteractionModel x;")
    p.write_text(s)
    return _solve(_MPI, case, of_env, timeout=60)


@pytest.fixture(scope="session")
def dpm_goldschmidt(tmp_path_factory, tutorials, of_env) -> Run:
    """DPMFoam Goldschmidt (pairCollision), 3 steps: '2 move-collide subCycles'."""
    case = _copy(tutorials / "DPMFoam" / "Goldschmidt", tmp_path_factory.mktemp("dpm") / "dpm")
    _util(["blockMesh"], case, of_env)
    _control(case, endTime="6e-5", writeInterval="1")
    return _solve(["DPMFoam"], case, of_env, timeout=60)


@pytest.fixture(scope="session")
def hopper(tmp_path_factory, tutorials, of_env) -> Run:
    """icoUncoupledKinematicParcelFoam hopperInitialState, 4 steps: no Courant lines."""
    src = tutorials / "icoUncoupledKinematicParcelFoam" / "hopper" / "hopperInitialState"
    case = _copy(src, tmp_path_factory.mktemp("hopper") / "hopper")
    _util(["blockMesh"], case, of_env)
    _control(case, endTime="2e-4", writeInterval="1")
    return _solve(["icoUncoupledKinematicParcelFoam"], case, of_env, timeout=60)
