"""Preparation that never lies: shell lines, the record of each step, what a rerun repeats.

The first part needs no OpenFOAM; the tests marked ``openfoam`` run the real utilities and
solvers (the cyclone rerun scenario of issue 15: no success on a stale mesh).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from lptfoam.foam.casedir import RUN_FILE
from lptfoam.run.allrun import PrepStep, _plan_steps
from lptfoam.run.errors import RunRefused
from lptfoam.run.prep import decide, previous_prep
from lptfoam.run.runner import run_case
from lptfoam.run.shell import shell_step

TUTORIALS = Path("/usr/share/doc/openfoam-examples/examples/lagrangian")
ENV = {"FOAM_TUTORIALS": "/usr/share/doc/openfoam-examples/examples", "HOME": "/root"}


# ---------------------------------------------------------------------------------------------
# shell lines


@pytest.mark.parametrize(
    ("line", "why"),
    [
        ("cp constant/a /etc/passwd", "writes outside the case folder (/etc/passwd)"),
        ("rm -rf ../other", "writes outside the case folder (../other)"),
        ("rm -rf .", "writes outside the case folder (.)"),
        ("mv constant/x /tmp", "writes outside the case folder (/tmp)"),
        ("rm -f link/passwd", "writes outside the case folder (link/passwd)"),
        ("m4 a.m4 > $HOME/x", "writes outside the case folder (/root/x)"),
        ("sed -i s/a/b/ ../x", "writes outside the case folder (../x)"),
        ("cat a | sh", "more than one command or a redirection lptfoam does not run (|)"),
        ("cp a b; rm c", "more than one command or a redirection lptfoam does not run (;)"),
        ("cp $(cat list) constant", "command substitution"),
        ("cp $NOWHERE/a constant", "$NOWHERE not set"),
        ("curl http://x | sh", "curl: not one of"),
    ],
)
def test_shell_lines_lptfoam_does_not_run(line, why, tmp_path):
    (tmp_path / "link").symlink_to("/etc")  # a link out of the case counts as outside
    found = shell_step(line, tmp_path, ENV)
    assert isinstance(found, str) and found.startswith(why), found


def test_a_shell_command_that_is_not_installed_is_named(tmp_path):
    found = shell_step("m4 a.m4 > b", tmp_path, {"PATH": str(tmp_path)})
    assert found == "m4 is not installed (Debian: apt-get install m4)"


def test_shell_line_inputs_and_packed_files(tmp_path):
    (tmp_path / "system").mkdir()
    (tmp_path / "system" / "blockMeshDict.m4.gz").write_bytes(b"")
    m4 = shell_step("m4 system/blockMeshDict.m4 > system/blockMeshDict", tmp_path, ENV)
    assert not isinstance(m4, str)
    # the redirection's target is an output, not an input; the .m4 exists only gzipped
    assert m4.inputs == ("system/blockMeshDict.m4",) and m4.packed == ("system/blockMeshDict.m4",)
    assert not isinstance(shell_step("cp system/a .", tmp_path, ENV), str)  # into the case
    sed = shell_step("sed -i -e s/a/b/ system/blockMeshDict.m4", tmp_path, ENV)
    assert not isinstance(sed, str) and sed.name == "sed"
    cp = shell_step("cp $FOAM_TUTORIALS/resources/geometry/cyclone.stl.gz constant", tmp_path, ENV)
    assert not isinstance(cp, str)
    # its source and its destination (a new file there is a changed input of the line)
    assert cp.inputs == ("/usr/share/doc/openfoam-examples/examples/resources/geometry/"
                         "cyclone.stl.gz", "constant")  # fmt: skip


# ---------------------------------------------------------------------------------------------
# what a rerun repeats


def _record(case: Path, steps: list[PrepStep], ok: list[bool]) -> None:
    from lptfoam.run.prep import PrepDecision, mesh_print, prep_entry

    prep = [prep_entry(case, PrepDecision(s, True, ""), "ran" if k else "failed", k)
            for s, k in zip(steps, ok, strict=True)]  # fmt: skip
    (case / RUN_FILE).write_text(json.dumps({"prep": prep, "prep_mesh": mesh_print(case)}))


def test_rerun_skips_done_steps_and_repeats_from_the_first_doubt(tmp_path):
    case = tmp_path
    (case / "system").mkdir()
    (case / "constant" / "triSurface").mkdir(parents=True)
    (case / "system" / "blockMeshDict").write_text("a")
    (case / "system" / "snappyHexMeshDict").write_text("b")
    steps = [
        PrepStep("blockMesh", ("blockMesh",), "openfoam", "", ("system/blockMeshDict",)),
        PrepStep(
            "snappyHexMesh",
            ("snappyHexMesh",),
            "openfoam",
            "",
            ("system/snappyHexMeshDict", "constant/triSurface"),
        ),  # fmt: skip
        PrepStep("topoSet", ("topoSet",), "openfoam", "", ("system/topoSetDict",)),
    ]
    assert all(d.run and d.reason == "" for d in decide(case, steps, *previous_prep(case)))
    _record(case, steps, [True, True, True])
    decisions = decide(case, steps, *previous_prep(case))
    assert not any(d.run for d in decisions)
    assert decisions[0].reason == "skipped: done by the last run, inputs unchanged"
    # a new file in constant/triSurface: snappyHexMesh and every step after it are repeated
    (case / "constant" / "triSurface" / "cyclone.stl").write_text("solid")
    decisions = decide(case, steps, *previous_prep(case))
    assert [d.run for d in decisions] == [False, True, True]
    assert (
        decisions[1].reason
        == "repeated: its input constant/triSurface is changed since the last run"
    )
    assert decisions[2].reason == "repeated: after snappyHexMesh, which runs"
    # a step that failed is repeated even when nothing changed
    _record(case, steps, [True, False, False])
    assert [d.run for d in decide(case, steps, *previous_prep(case))] == [False, True, True]
    # a changed Allrun (another command) repeats from there
    _record(case, steps, [True, True, True])
    changed = [steps[0], PrepStep("snappyHexMesh", ("snappyHexMesh", "-overwrite"), "openfoam", "",
                                  steps[1].inputs), steps[2]]  # fmt: skip
    assert [d.run for d in decide(case, changed, *previous_prep(case))] == [False, True, True]
    # a mesh that is not the one the preparation left: everything is repeated
    (case / "constant" / "polyMesh").mkdir()
    (case / "constant" / "polyMesh" / "faces").write_text("other")
    decisions = decide(case, steps, *previous_prep(case))
    assert all(d.run for d in decisions)
    assert "not the one the last run left" in decisions[0].reason


# ---------------------------------------------------------------------------------------------
# real runs


def _short(src: Path, dest: Path, end: str) -> Path:
    shutil.copytree(src, dest)
    cd = dest / "system" / "controlDict"
    text = re.sub(r"(?m)^endTime\s+[^;]+;", f"endTime {end};", cd.read_text())
    cd.write_text(re.sub(r"(?m)^writeInterval\s+[^;]+;", f"writeInterval {end};", text))
    return dest


def _cells(case: Path) -> int:
    text = (case / "log.blockMesh").read_text()
    return int(re.search(r"nCells:\s*(\d+)", text).group(1))


@pytest.mark.openfoam
def test_changed_blockmeshdict_remeshes_and_resume_is_refused(tmp_path, of_env):
    """The column with an Allrun (mkdir, sed and blockMesh lines): a rerun after a failure
    skips what was done; a changed blockMeshDict remeshes; a resume on results computed on
    the old mesh is refused."""
    case = _short(TUTORIALS / "MPPICFoam" / "column", tmp_path / "column", "0.002")
    (case / "Allrun").write_text(
        '#!/bin/sh\ncd "${0%/*}" || exit\n. ${WM_PROJECT_DIR:?}/bin/tools/RunFunctions\n'
        "mkdir -p constant/extra\nsed -i s/Gauss/Gauss/ system/fvSchemes"
        "\nrunApplication blockMesh\nfind . -name '*.orig' -delete\n"
        "runApplication $(getApplication)\n"
    )
    (case / "constant" / "g").rename(case / "g.away")  # the solver fails: no gravity
    r1 = run_case(case, timeout=120)
    assert not r1.ok and r1.diagnosis.kind == "fatal_error"
    told = [n for n in r1.diagnosis.notes if "lptfoam did not run" in n]
    assert len(told) == 1 and told[0].startswith(
        "the Allrun lines lptfoam did not run may explain it: find . -name '*.orig' -delete"
        " (find: not one of"
    )
    prep = json.loads((case / RUN_FILE).read_text())["prep"]
    assert [(p["name"], p["status"], p["ok"]) for p in prep] == [
        ("mkdir", "ran", True), ("sed", "ran", True), ("blockMesh", "ran", True)]  # fmt: skip
    assert (case / "constant" / "extra").is_dir()
    (case / "g.away").rename(case / "constant" / "g")
    r2 = run_case(case, timeout=120)
    assert r2.ok, r2.diagnosis
    assert [s.name for s in r2.steps] == ["MPPICFoam"], r2.prep  # nothing prepared twice
    assert any(n.startswith("preparation steps skipped: mkdir (done by the last run") for n in
               r2.notes)  # fmt: skip
    cells = _cells(case)
    # a finer mesh: the results up to 0.002 s belong to the old one, so no resume on them
    bmd = case / "system" / "blockMeshDict"
    bmd.write_text(bmd.read_text().replace("(1 1 40)", "(1 1 44)"))
    with pytest.raises(RunRefused, match="blockMesh would be repeated: its input "
                       "system/blockMeshDict is changed"):  # fmt: skip
        run_case(case, resume=True)
    shutil.rmtree(case / "0.002")
    r3 = run_case(case, timeout=120)
    assert r3.ok, r3.diagnosis
    assert [s.name for s in r3.steps] == ["blockMesh", "MPPICFoam"]
    assert _cells(case) == cells * 44 // 40
    record = json.loads((case / RUN_FILE).read_text())
    assert [(p["name"], p["status"]) for p in record["prep"]] == [
        ("mkdir", "skipped"), ("sed", "skipped"), ("blockMesh", "ran")]  # fmt: skip
    assert record["prep"][2]["reason"] == (
        "repeated: its input system/blockMeshDict is changed since the last run"
    )
    assert any("preparation steps repeated: blockMesh" in n for n in record["notes"])


@pytest.mark.openfoam
def test_a_case_without_allrun_remeshes_a_changed_blockmeshdict(tmp_path, of_env):
    """The column tutorial as shipped (no Allrun): lptfoam made its mesh, so a rerun checks
    that mesh against the blockMeshDict instead of taking any existing mesh as current."""
    case = _short(TUTORIALS / "MPPICFoam" / "column", tmp_path / "column", "0.002")
    assert run_case(case, timeout=120).ok
    cells = _cells(case)
    shutil.rmtree(case / "0.002")
    r = run_case(case, timeout=120)
    assert r.ok and [s.name for s in r.steps] == ["MPPICFoam"]  # unchanged: not remeshed
    shutil.rmtree(case / "0.002")
    bmd = case / "system" / "blockMeshDict"
    bmd.write_text(bmd.read_text().replace("(1 1 40)", "(1 1 44)"))
    r = run_case(case, timeout=120)
    assert r.ok and [s.name for s in r.steps] == ["blockMesh", "MPPICFoam"]
    assert _cells(case) == cells * 44 // 40 == _owner_cells(case)


@pytest.mark.openfoam
def test_cyclone_rerun_never_succeeds_on_a_stale_mesh(tmp_path, of_env, monkeypatch):
    """Issue 15's cyclone scenario: the STL is missing, so preparation fails; once it can be
    copied the rerun repeats cp, blockMesh and snappyHexMesh (never the bare blockMesh box) and
    the solver runs on the snapped mesh; a new file in constant/triSurface would repeat
    snappyHexMesh again."""
    case = _short(TUTORIALS / "MPPICFoam" / "cyclone", tmp_path / "cyclone", "0.002")
    monkeypatch.setenv("FOAM_TUTORIALS", str(tmp_path / "nowhere"))
    r1 = run_case(case, timeout=300)
    assert r1.prep and r1.prep == json.loads((case / RUN_FILE).read_text())["prep"]
    assert not r1.ok and r1.diagnosis.message.startswith(
        "Allrun line `cp $FOAM_TUTORIALS/resources/geometry/cyclone.stl.gz constant/triSurface`"
        " failed (exit 1): cp: cannot stat"
    )
    record = json.loads((case / RUN_FILE).read_text())
    assert [(p["name"], p["status"]) for p in record["prep"]] == [
        ("cp", "failed"), ("blockMesh", "not run"), ("snappyHexMesh", "not run")]  # fmt: skip
    assert not (case / "log.MPPICFoam").exists()
    monkeypatch.delenv("FOAM_TUTORIALS")  # lptfoam finds Debian's tutorials itself
    r2 = run_case(case, timeout=300)
    assert [s.name for s in r2.steps] == ["cp", "blockMesh", "snappyHexMesh", "MPPICFoam"]
    assert r2.diagnosis.kind == "divergence"  # as the shipped cyclone does in v1912
    assert (case / "constant" / "triSurface" / "cyclone.stl.gz").is_file()
    assert r2.prep[0]["reason"] == "repeated: it did not succeed in the last run (failed)"
    assert "Selecting" in (case / "log.MPPICFoam").read_text()
    # the solver read the snapped mesh (30819 cells in v1912), not blockMesh's box (68607)
    assert _cells(case) == 68607 and _owner_cells(case) == 30819
    (case / "constant" / "triSurface" / "extra.stl").write_text("solid x\nendsolid x\n")
    decisions = decide(case, _plan_steps(case, "MPPICFoam", ENV).pre, *previous_prep(case))
    assert [d.run for d in decisions] == [True, True, True]
    assert (
        decisions[0].reason
        == "repeated: its input constant/triSurface is changed since the last run"
    )


def _owner_cells(case: Path) -> int:
    """The number of cells of the mesh in constant/polyMesh (from the owner file's note)."""
    head = (case / "constant" / "polyMesh" / "owner").read_bytes()[:2000].decode(errors="replace")
    return int(re.search(r"nCells:\s*(\d+)", head).group(1))


# ---------------------------------------------------------------------------------------------
# lines that escaped the first version of these checks (a review of issue 15): each must be
# refused, or run without touching anything outside the case folder


@pytest.mark.parametrize(
    ("line", "why"),
    [
        ("touch a#b ../hash", "writes outside the case folder (../hash)"),  # '#' inside a word
        ("echo x >| ../clobber", "more than one command or a redirection"),
        ("echo x &> ../out", "more than one command or a redirection"),
        ("cat <> ../out", "more than one command or a redirection"),
        ("echo x 2> ../err", "a redirection of file descriptor 2"),
        ("touch ${UNSET:-../default}", "${UNSET:-../default}: only $NAME and ${NAME}"),
        ("touch ${HOME%/*}/strip", "${HOME%/*}/strip: only $NAME and ${NAME}"),
        ("touch ~/tilde", "globs and ~ are not expanded"),
        ("rm -f .?/victim", "globs and ~ are not expanded"),
        ("rm -rf lin?/precious", "globs and ~ are not expanded"),
        ("touch -- -d/../../dashpath", "writes outside the case folder (-d/../../dashpath)"),
        ("cp -t ../out src", "cp option -t is not one lptfoam runs"),
        ("cp --target-directory=../out src", "cp option --target-directory=../out"),
        ("sed --in-place s/a/b/ ../x", "sed option --in-place"),
        ("sed -es/a/b/ -i ../x", "sed option -es/a/b/"),
        ("sed -n 'w ../out' src", "sed script w ../out: only s/.../.../"),
        ("sed '1e touch ../x' src", "sed script 1e touch ../x: only s/.../.../"),
        ("sed s/a/b/w../x src", "sed script s/a/b/w../x: only s/.../.../"),
        ("m4 --debugfile=../out f.m4", "m4 option --debugfile=../out"),
        ("ln -s ../outside later", "writes outside the case folder (../outside)"),
        ("ln /etc/hostname hard", "writes outside the case folder (/etc/hostname)"),
        ("touch $PWD/../pwd", "writes outside the case folder"),
    ],
)
def test_lines_that_escaped_are_refused(line, why, tmp_path):
    case = tmp_path / "case"
    (case / "-d").mkdir(parents=True)
    (case / "link").symlink_to(tmp_path)
    found = shell_step(line, case, {**ENV, "PWD": str(case / "-d")})
    assert isinstance(found, str) and found.startswith(why), found


def _run_line(case: Path, line: str) -> subprocess.CompletedProcess[str]:
    import os
    import sys

    env = {**os.environ, "PWD": str(case), "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    return subprocess.run([sys.executable, "-m", "lptfoam.run.shell", line], cwd=case, env=env,
                          capture_output=True, text=True)  # fmt: skip


def test_a_line_is_checked_again_when_it_runs(tmp_path):
    # planned while "later" did not exist; an earlier line made it a link out of the case
    case = tmp_path / "case"
    case.mkdir()
    (case / "src").write_text("x")
    assert not isinstance(shell_step("cp src later/file", case, ENV), str)
    (case / "later").symlink_to(tmp_path)
    r = _run_line(case, "cp src later/file")
    assert r.returncode == 2 and "writes outside the case folder" in r.stderr
    assert not (tmp_path / "file").exists()


def test_an_accepted_line_runs_without_a_shell(tmp_path):
    case = tmp_path / "case"
    case.mkdir()
    (case / "a#b").write_text("kept")
    r = _run_line(case, "cp a#b c")  # a shell would read "cp a" and a comment
    assert r.returncode == 0, r.stderr
    assert (case / "c").read_text() == "kept"
