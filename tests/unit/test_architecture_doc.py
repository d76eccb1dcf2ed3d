"""docs/architecture.md's table of layers is the one tests/unit/test_layers.py enforces."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

HERE = Path(__file__).resolve().parent
DOC = HERE.parents[1] / "docs" / "architecture.md"


def _enforced() -> list[tuple[str, ...]]:
    spec = importlib.util.spec_from_file_location("_layers_rule", HERE / "test_layers.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return list(module.LAYERS)


def test_the_layer_table_matches_the_enforced_layers():
    rows = re.findall(r"^\| (\d+)(?: \(CLI\))? \| (.+) \|$", DOC.read_text(), re.M)
    documented = [tuple(re.findall(r"`([\w.]+)`", names)) for _, names in rows]
    assert [int(n) for n, _ in rows] == list(range(len(rows)))
    assert documented == _enforced()
