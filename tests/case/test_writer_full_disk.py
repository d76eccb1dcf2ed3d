"""A case written to a full disk: one line naming the folder, exit 1, nothing left (issue 12)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_generate_on_a_full_disk_names_the_folder_and_leaves_nothing(small_tmpfs: Path) -> None:
    out = small_tmpfs / "case"
    r = subprocess.run(
        [sys.executable, "-m", "lptfoam.cli", "generate", str(ROOT / "cases/settling-column.toml"),
         "-o", str(out)],
        capture_output=True, text=True, cwd=ROOT,
    )  # fmt: skip
    assert r.returncode == 1, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert lines[0].startswith(f"disk full: cannot write in {small_tmpfs}"), lines[0]
    assert list(small_tmpfs.iterdir()) == []  # no case, no temporary folder


def test_an_output_path_through_a_file_exits_2_naming_it(tmp_path: Path) -> None:
    # found by a smoke test: `-o /proc/x` or a path through a file ended in an internal error
    (tmp_path / "afile").write_text("")
    out = tmp_path / "afile" / "case"
    r = subprocess.run(
        [sys.executable, "-m", "lptfoam.cli", "generate", str(ROOT / "cases/settling-column.toml"),
         "-o", str(out)],
        capture_output=True, text=True, cwd=ROOT,
    )  # fmt: skip
    assert r.returncode == 2, r.stderr
    assert f"{out}: no case can be written there (a part of the path is not a folder)" in r.stderr
    assert "internal error" not in r.stderr and "Traceback" not in r.stderr
