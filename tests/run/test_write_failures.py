"""A run that cannot write: a full disk or a read-only case folder is a diagnosis with exit
code 1, never a traceback, and the last good state (time folders, run record) is kept.

The real runs need root to mount a small tmpfs (the fixture skips, saying so, elsewhere).
"""

from __future__ import annotations

import hashlib
import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from synthlog import run
from test_runner import cloud_mass, lptfoam, scene_case

from lptfoam.foam.atomic import WriteFailed, classify
from lptfoam.foam.casedir import RUN_FILE, SERIES_FILE
from lptfoam.run.disk import solver_write_failure, write_failure
from lptfoam.run.logparse import parse_log
from lptfoam.run.process import StepResult


def tree_hashes(case: Path, times: list[str]) -> dict[str, str]:
    """sha256 of every file of the given time folders."""
    return {
        str(p.relative_to(case)): hashlib.sha256(p.read_bytes()).hexdigest()
        for t in times
        for p in sorted((case / t).rglob("*"))
        if p.is_file()
    }


def flat(text: str) -> str:
    """Console output on one line (rich wraps long lines at 80 columns off a terminal)."""
    return " ".join(text.split())


@pytest.mark.openfoam
def test_disk_fills_during_a_run_then_resume_recovers(tmpfs, of_env, monkeypatch):
    monkeypatch.setenv("COLUMNS", "500")  # paths on one line
    disk = tmpfs("12m")
    case = scene_case(disk, end=0.02, write=0.01)
    first = lptfoam("run", str(case), "--no-report")
    assert first.returncode == 0, first.stdout + first.stderr
    record = (case / RUN_FILE).read_bytes()
    series = (case / SERIES_FILE).read_bytes()
    kept = tree_hashes(case, ["0.01", "0.02"])
    _, mass = cloud_mass(case, "0.02")

    # continue to 0.1 s on a disk with room for about one and a half more written times
    control = case / "system" / "controlDict"
    control.write_text(re.sub(r"(?m)^endTime\s+[^;]+;", "endTime 0.1;", control.read_text()))
    one_write = sum(p.stat().st_size for p in (case / "0.02").rglob("*") if p.is_file())
    ballast = disk / "ballast"
    ballast.write_bytes(bytes(shutil.disk_usage(disk).free - 3 * one_write // 2))
    full = lptfoam("run", str(case), "--resume", "--no-report")
    out = flat(full.stdout + full.stderr)
    assert full.returncode == 1, out
    assert "Traceback" not in out and "disk_full:" in out
    assert re.search(r"disk full: cannot write in \S+ \(needed [\d.]+ kB, \d+ B free\)", out)
    assert shutil.disk_usage(disk).free < one_write  # the disk really filled
    assert (case / RUN_FILE).read_bytes() == record  # the last good record, not a 0-byte one
    assert (case / SERIES_FILE).read_bytes() == series
    assert tree_hashes(case, ["0.01", "0.02"]) == kept

    # a resume on the full disk says so at once and changes nothing
    again = lptfoam("run", str(case), "--resume", "--no-report")
    assert again.returncode == 1 and "not resumed: disk full" in flat(again.stdout)
    assert (case / RUN_FILE).read_bytes() == record
    assert tree_hashes(case, ["0.01", "0.02"]) == kept

    # space freed: the resume recovers (the half-written time is quarantined)
    ballast.unlink()
    ok = lptfoam("run", str(case), "--resume", "--no-report")
    assert ok.returncode == 0, ok.stdout + ok.stderr
    rec = json.loads((case / RUN_FILE).read_text())
    assert rec["ok"] and rec["diagnosis"]["kind"] == "success"
    # and the record says what a resumed run is (v1912 restarts the random generator)
    assert any("a different sample" in n and "isotropyModel stochastic" in n for n in rec["notes"])
    # and so does the report
    rep = lptfoam("report", str(case))
    assert rep.returncode == 0, rep.stdout + rep.stderr
    assert "a different sample" in (case / "report.html").read_text()
    assert tree_hashes(case, ["0.01", "0.02"]) == kept
    n, mass_end = cloud_mass(case, "0.1")  # a closed column: every parcel is still there
    assert n == 3000 and mass_end == pytest.approx(mass, rel=1e-9)


@pytest.mark.openfoam
def test_read_only_case_folder(tmpfs, of_env, monkeypatch):
    monkeypatch.setenv("COLUMNS", "500")  # paths on one line
    disk = tmpfs("4m")
    case = scene_case(disk, end=0.01, write=0.01)
    before = sorted(p.name for p in case.iterdir())
    subprocess.run(["mount", "-o", "remount,ro", str(disk)], check=True)
    p = lptfoam("run", str(case), "--no-report")
    out = flat(p.stdout + p.stderr)
    assert p.returncode == 1, out
    assert "Traceback" not in out and "permission_denied:" in out
    assert f"read-only file system: cannot write in {case}" in out
    assert sorted(p.name for p in case.iterdir()) == before


# ---------------------------------------------------------------------------------------------
# the solver's write failures, from its log and the free space


def step(returncode: int | None, **kw) -> StepResult:
    return StepResult("MPPICFoam", ["MPPICFoam"], returncode, "log.MPPICFoam", 1.0, **kw)


# what v1912 prints when a field write fails (IOstream::check), copied from a real full disk
IO_WRITE = """

--> FOAM FATAL IO ERROR:
error in IOstream "{file}" for operation Foam::Ostream& Foam::UList<T>::writeList(Foam::Ostream&, Foam::label) const [with T = Foam::Vector<double>; Foam::label = int]

file: {file} at line 21.

    From function virtual bool Foam::IOstream::check(const char*) const
    in file db/IOstreams/IOstreams/IOstream.C at line 55.

FOAM exiting
"""  # noqa: E501


def test_ioerror_in_the_log_is_a_full_disk_only_without_room(tmpfs):
    disk = tmpfs("1m")
    (disk / "0.1").mkdir()
    (disk / "0.1" / "U").write_bytes(bytes(100_000))  # a written time takes 100 kB
    log = parse_log(run([0.1, 0.2], end=False) + IO_WRITE.format(file=disk / "0.2" / "U"))
    assert solver_write_failure(disk, log, step(1), 0.0) is None  # room left: not the disk
    (disk / "ballast").write_bytes(bytes(shutil.disk_usage(disk).free - 50_000))
    full = solver_write_failure(disk, log, step(1), 0.0)
    assert isinstance(full, WriteFailed) and full.kind == "disk full"
    assert full.folder == disk and full.needed == 100_000
    # a log cut off without a message (the log shares the full disk) is the same failure
    cut = parse_log(run([0.1, 0.2], end=False))
    assert solver_write_failure(disk, cut, step(1), 0.0).kind == "disk full"
    # lptfoam's own stops, a success and a crash with a stack trace are not
    assert solver_write_failure(disk, cut, step(-15, stopped="divergence"), 0.0) is None
    assert solver_write_failure(disk, cut, step(-15, timed_out=True), 0.0) is None
    assert solver_write_failure(disk, parse_log(run([0.1])), step(0), 0.0) is None


def test_write_failure_names_folder_and_remedy(tmp_path):
    full = classify(OSError(28, "No space left on device"), tmp_path, 2_000_000)
    d = write_failure(full, "MPPICFoam could not write", tmp_path / "case")
    assert (d.ok, d.kind, d.severity) == (False, "disk_full", "error")
    assert d.message.startswith(f"MPPICFoam could not write: disk full: cannot write in {tmp_path}")
    assert "(needed 2.0 MB" in d.message and "--resume" in d.suggestion
    assert d.evidence["needed_bytes"] == 2_000_000 and d.evidence["folder"] == str(tmp_path)
    refused = classify(PermissionError(13, "Permission denied"), tmp_path)
    denied = write_failure(refused, "x", tmp_path)
    assert denied.kind == "permission_denied" and "writable" in denied.suggestion
