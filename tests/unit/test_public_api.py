"""The public API (``lptfoam/__init__.py``): lazy, complete, and the only door of the CLI."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import lptfoam

PACKAGE = Path(lptfoam.__file__).resolve().parent
#: the CLI layer's own modules (tests/unit/test_layers.py): cli.py may use them beside the API
CLI_LAYER = {"lptfoam.entry"}
HEAVY = ("numpy", "pydantic", "foamlib", "pandas", "matplotlib", "jinja2", "click", "rich")


def test_import_loads_no_submodule_and_no_heavy_library():
    code = (
        "import sys, lptfoam; "
        f"print(sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r} "
        "or m.startswith('lptfoam.')))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"


def test_every_public_name_resolves_and_is_listed():
    for name in lptfoam.__all__:
        assert getattr(lptfoam, name) is not None, name
    assert set(lptfoam.__all__) <= set(dir(lptfoam))
    assert len(set(lptfoam.__all__)) == len(lptfoam.__all__)


def test_public_names_are_the_packages_own_objects():
    from lptfoam.advisor.plan import Plan
    from lptfoam.results.case_results import Results
    from lptfoam.run.record import RunResult
    from lptfoam.scene import Scene, load_scene

    assert lptfoam.load_scene is load_scene
    assert lptfoam.Scene is Scene
    assert lptfoam.Plan is Plan
    assert lptfoam.RunResult is RunResult
    assert lptfoam.Results is Results
    assert isinstance(
        lptfoam.advise(load_scene(lptfoam.bundled_cases() / "settling-column.toml")), Plan
    )


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        _ = lptfoam.nope  # type: ignore[attr-defined]


def _lptfoam_imports(path: Path) -> list[tuple[int, str]]:
    """(line, module) of every import of lptfoam in ``path``, at any depth, relative ones
    resolved; ``from lptfoam import x`` is ``lptfoam``."""
    tree = ast.parse(path.read_text(), filename=str(path))
    own = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts[:-1])
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = own.split(".")[: len(own.split(".")) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out.append((node.lineno, mod))
    return [(line, m) for line, m in out if m == "lptfoam" or m.startswith("lptfoam.")]


def test_cli_uses_only_the_public_api():
    found = _lptfoam_imports(PACKAGE / "cli.py")
    assert any(m == "lptfoam" for _, m in found)  # the parser sees the API's imports
    bad = [f"cli.py:{line} imports {m}" for line, m in found if m != "lptfoam"
           and m not in CLI_LAYER]  # fmt: skip
    assert not bad, "cli.py must import lptfoam only through the public API:\n" + "\n".join(bad)


def test_the_import_parser_sees_submodule_imports():
    """Guard against a parser that finds nothing: it must see report/html.py's imports."""
    found = {m for _, m in _lptfoam_imports(PACKAGE / "report" / "html.py")}
    assert "lptfoam.results.case_results" in found
    assert "lptfoam" in found  # ``from lptfoam import __version__``


def test_a_name_follows_its_defining_module(monkeypatch):
    """Nothing is cached in the package: patching where a function lives patches the API
    (the CLI's crash tests plant their bugs that way)."""
    from lptfoam.report import html

    original = lptfoam.write_report
    monkeypatch.setattr(html, "write_report", len)
    assert lptfoam.write_report is len
    monkeypatch.undo()
    assert lptfoam.write_report is original
