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
