"""Dictionary edits through foamlib: in place for every other byte, and atomic."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from lptfoam.foam.atomic import WriteFailed
from lptfoam.foam.dictionary import MissingEntry, read_control, set_control, set_entries

CONTROL = """FoamFile
{
    version     2.0;
    format      ascii;
    class       dictionary;
    object      controlDict;
}
// a comment the edit must keep
application     MPPICFoam;
startFrom       startTime;
endTime         0.6;
writeInterval   0.05;
functions
{
}
"""


def case_with_control(root: Path) -> Path:
    (root / "system").mkdir(parents=True)
    (root / "system" / "controlDict").write_text(CONTROL)
    return root


def test_set_control_changes_only_the_entry(tmp_path):
    case = case_with_control(tmp_path / "c")
    set_control(case, endTime=1.2)
    # foamlib rewrites the changed entry on a line of its own; every other line stays
    lines = [s for s in (case / "system" / "controlDict").read_text().splitlines() if s]
    want = [s for s in CONTROL.splitlines() if s]
    changed = [i for i, (a, b) in enumerate(zip(lines, want, strict=True)) if a != b]
    assert [lines[i].split() for i in changed] == [["endTime", "1.2;"]]
    assert read_control(case)["endTime"] == 1.2
    assert [p.name for p in (case / "system").iterdir()] == ["controlDict"]


def test_set_control_keeps_the_permissions(tmp_path):
    case = case_with_control(tmp_path / "c")
    path = case / "system" / "controlDict"
    path.chmod(0o640)
    set_control(case, startFrom="latestTime")
    assert path.stat().st_mode & 0o777 == 0o640


def test_set_control_creates_a_missing_control_dict(tmp_path):
    (tmp_path / "system").mkdir()
    set_control(tmp_path, endTime=2)
    assert read_control(tmp_path)["endTime"] == 2


def test_missing_entry_leaves_the_file_untouched(tmp_path):
    case = case_with_control(tmp_path / "c")
    path = case / "system" / "controlDict"
    with pytest.raises(MissingEntry):
        set_entries(path, {("endTime",): 3, ("solution", "maxCo"): 0.3})
    assert path.read_text() == CONTROL
    assert [p.name for p in path.parent.iterdir()] == ["controlDict"]


def test_a_full_disk_keeps_the_old_control_dict(tmpfs):
    disk = tmpfs("64k")
    case = case_with_control(disk / "c")
    filler = disk / "filler"
    fd = os.open(filler, os.O_WRONLY | os.O_CREAT)
    try:  # leave less room than one more copy of the file
        while True:
            os.write(fd, b"x" * 512)
    except OSError:
        pass
    finally:
        os.close(fd)
    free = shutil.disk_usage(disk).free
    assert free < len(CONTROL)
    with pytest.raises(WriteFailed) as info:
        set_control(case, endTime=9.9)
    assert info.value.kind == "disk full"
    assert (case / "system" / "controlDict").read_text() == CONTROL
    assert sorted(os.listdir(case / "system")) == ["controlDict"]


# -- read_control's fast path: what foamlib gives, or nothing --------------------------------

EXAMPLES = Path("/usr/share/doc/openfoam-examples/examples")


def _controls() -> list[Path]:
    return sorted(EXAMPLES.rglob("controlDict*")) if EXAMPLES.is_dir() else []


def test_fast_path_agrees_with_foamlib_on_every_tutorial_controldict():
    import gzip

    from foamlib import FoamFile

    from lptfoam.foam.dictionary import CONTROL_KEYS, _plain, _simple_entries

    files = _controls()
    assert len(files) > 300, "the Debian examples (openfoam-examples) are not installed"
    compared = 0
    for f in files:
        raw = f.read_bytes()
        raw = gzip.decompress(raw) if f.suffix == ".gz" else raw
        try:
            ref = FoamFile.loads(raw, include_header=True)
        except Exception:  # noqa: BLE001 - foamlib cannot read it: nothing to compare
            continue
        fast = _simple_entries(raw)
        if fast is None:
            continue
        compared += 1
        want = {k: _plain(ref[k]) for k in CONTROL_KEYS if k in ref}
        got = {k: _plain(fast[k]) for k in CONTROL_KEYS if k in fast}
        assert got == want, f
        assert all(type(got[k]) is type(want[k]) for k in want), f
    assert compared > 300  # measured: 393 of the 399 foamlib reads take the fast path


@pytest.mark.parametrize(
    "text",
    [
        b'#include "other"\nendTime 1;\n',
        b"endTime $end;\n",
        b"endTime 1;\nendTime 2;\n",
        b"#remove endTime\n",
        b'application "MPPICFoam";\n',
        b"endTime (1 2);\n",
        b"functions { unclosed\n",
    ],
)
def test_fast_path_gives_up_on_anything_but_plain_entries(text):
    from lptfoam.foam.dictionary import _simple_entries

    assert _simple_entries(text) is None


def test_fast_path_skips_sub_dictionaries_and_unread_lists():
    from lptfoam.foam.dictionary import _simple_entries

    text = (b'FoamFile { format ascii; location "system"; }\nlibs ("a.so" "b}.so");\n'
            b"functions { #includeFunc probes\n f { type x; } }\nendTime 0.6; // done\n"
            b"/* deltaT 9; */ deltaT 1e-3;\nrunTimeModifiable yes;\n")  # fmt: skip
    assert _simple_entries(text) == {"endTime": 0.6, "deltaT": 0.001, "runTimeModifiable": True}
