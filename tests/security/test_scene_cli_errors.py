"""Never a traceback on the console (issue 12, "What to build" 3): one top-level handler turns an
expected error into its one-line message (exit 2 bad input, 1 failed run or write), an unexpected
one into a traceback file named on one line (exit 1), and Ctrl-C into exit 130.

An unexpected error has no reliable trigger in correct code, so these tests make one: a bug is
planted in a function the command calls (monkeypatch), which is what such a test is for."""

from __future__ import annotations

import errno
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from click.testing import CliRunner
from scene_inputs import scene_data, write_scene

from lptfoam.advisor import advise as advise_module
from lptfoam.case import writer
from lptfoam.cli import main
from lptfoam.report import html
from lptfoam.sweep import orchestrate
from lptfoam.sweep.cli import sweep


def planted_bug(*args: object, **kwargs: object) -> None:
    raise ZeroDivisionError("float division by zero")


@pytest.fixture
def crash_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """The temporary folder crash reports go to when a command has no folder of its own."""
    folder = tmp_path / "tmp"
    folder.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(folder))
    return folder


def one_line_naming_a_report(stderr: str) -> Path:
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert "Traceback" not in stderr and "internal error" in lines[0], stderr
    report = Path(lines[0].rsplit("the traceback is in ", 1)[1])
    text = report.read_text()
    assert "Traceback (most recent call last)" in text and "ZeroDivisionError" in text
    return report


def test_unexpected_error_writes_its_traceback_to_a_file(tmp_path, crash_dir, monkeypatch):
    monkeypatch.setattr(advise_module, "advise", planted_bug)
    out = tmp_path / "case"
    result = CliRunner().invoke(main, ["generate", str(write_scene(tmp_path, scene_data())),
                                       "-o", str(out)])  # fmt: skip
    assert result.exit_code == 1
    report = one_line_naming_a_report(result.stderr)
    assert report.parent == crash_dir  # the case folder was never made, and is not made now
    assert not out.exists()


def test_the_traceback_goes_into_the_case_folder_when_there_is_one(tmp_path, crash_dir,
                                                                    monkeypatch):  # fmt: skip
    case = tmp_path / "case"
    assert CliRunner().invoke(main, ["generate", str(write_scene(tmp_path, scene_data())),
                                     "-o", str(case)]).exit_code == 0  # fmt: skip
    monkeypatch.setattr(html, "write_report", planted_bug)
    result = CliRunner().invoke(main, ["report", str(case)])
    assert result.exit_code == 1
    assert one_line_naming_a_report(result.stderr).parent == case
    assert not list(crash_dir.iterdir())


def test_ctrl_c_exits_130_and_leaves_nothing(tmp_path, monkeypatch):
    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(writer, "write_case", interrupted)
    out = tmp_path / "case"
    result = CliRunner().invoke(main, ["generate", str(write_scene(tmp_path, scene_data())),
                                       "-o", str(out)])  # fmt: skip
    assert result.exit_code == 130, result.output
    assert "interrupted" in result.stderr and "Traceback" not in result.stderr
    assert not out.exists()


def test_a_full_disk_is_a_one_line_failure(tmp_path, crash_dir, monkeypatch):
    out = tmp_path / "case"

    def full(*args: object, **kwargs: object) -> None:
        raise OSError(errno.ENOSPC, "No space left on device", str(out / "system" / "controlDict"))

    monkeypatch.setattr(writer, "write_case", full)
    result = CliRunner().invoke(main, ["generate", str(write_scene(tmp_path, scene_data())),
                                       "-o", str(out)])  # fmt: skip
    assert result.exit_code == 1
    assert result.stderr.strip().splitlines() == [f"disk full: cannot write in {out / 'system'}"]
    assert not list(crash_dir.iterdir())


def test_the_sweep_entry_point_has_the_same_handler(tmp_path, crash_dir, monkeypatch):
    monkeypatch.setattr(orchestrate, "prepare", planted_bug)
    sweep_file = (
        Path(__file__).resolve().parents[2] / "cases" / "sweeps" / "settling-particle-dt.toml"
    )
    result = CliRunner().invoke(sweep, ["run", str(sweep_file), "-o", str(tmp_path / "s")])
    assert result.exit_code == 1
    assert one_line_naming_a_report(result.stderr).parent == crash_dir


def test_a_real_process_prints_one_line(tmp_path, crash_dir):
    """Through click's own entry (``main()``), as ``lptfoam`` runs it, with the bug planted."""
    code = (
        "import sys, tempfile; tempfile.tempdir = sys.argv.pop(1)\n"
        "import lptfoam.advisor.advise as a\n"
        "def bug(*args): raise ZeroDivisionError('float division by zero')\n"
        "a.advise = bug\n"
        "from lptfoam.cli import main; main()\n"
    )
    scene = write_scene(tmp_path, scene_data())
    proc = subprocess.run([sys.executable, "-c", code, str(crash_dir), "generate", str(scene),
                           "-o", str(tmp_path / "case")], capture_output=True, text=True,
                          timeout=120)  # fmt: skip
    assert proc.returncode == 1, proc.stderr
    assert one_line_naming_a_report(proc.stderr).parent == crash_dir


@pytest.mark.parametrize(
    "command", [["report", "{case}"], ["sweep", "run", "{sweep}", "--dry-run"]]
)
def test_an_output_path_that_cannot_exist_is_bad_input(tmp_path, command):
    # found by a smoke test: `-o /proc/x` or a path through a file was an internal error
    (tmp_path / "afile").write_text("")
    case = tmp_path / "case"
    (case / "system").mkdir(parents=True)
    (case / "system" / "controlDict").write_text("FoamFile { object controlDict; }\nendTime 1;\n")
    sweep = Path(__file__).resolve().parents[2] / "cases" / "sweeps" / "settling-particle-dt.toml"
    args = [a.format(case=case, sweep=sweep) for a in command]
    out = tmp_path / "afile" / "x"
    root = Path(__file__).resolve().parents[2]
    r = subprocess.run([sys.executable, "-m", "lptfoam.cli", *args, "-o", str(out)],
                       capture_output=True, text=True, cwd=root)  # fmt: skip
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip() == f"{out}: Not a directory (not a usable path)", r.stderr
