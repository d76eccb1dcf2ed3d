"""Named conformance checks of a catalogue type, in the manner of scikit-learn's check_estimator.

:func:`check_sub_model` runs every check that needs only the class. The others take what a real
case made of the type: the parsed cloud dictionary (:func:`check_written`, which finds the type
where its family's ``slot`` says OpenFOAM reads it), the template folders
(:func:`check_template_exists`) and the solver log (:func:`check_log_proves`). Every check raises
AssertionError naming the type and what is wrong; tests/models and a new type's own test call
them (docs/extending.md).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

from lptfoam.models.base import ALL_SOLVERS, SubModel
from lptfoam.models.forces import DragModel
from lptfoam.models.registry import FAMILIES, REGISTRY, proof_text

__all__ = [
    "STATIC_CHECKS", "check_documented", "check_drag_law", "check_log_proves",
    "check_parameter_object", "check_proof", "check_registered", "check_solvers",
    "check_sub_model", "check_template_exists", "check_template_name", "check_written",
    "located",
]  # fmt: skip


def _name(cls: type[SubModel]) -> str:
    return f"{cls.family}.{cls.of_type}"


def check_registered(cls: type[SubModel]) -> None:
    """A SubModel that the registry holds under its family and OpenFOAM type."""
    assert isinstance(cls, type) and issubclass(cls, SubModel), f"{cls!r} is not a SubModel"
    assert REGISTRY.get(cls.family, {}).get(cls.of_type) is cls, f"{_name(cls)} not registered"


def check_parameter_object(cls: type[SubModel]) -> None:
    """Frozen and strict: a value cannot change, an unknown key is refused."""
    assert cls.model_config["frozen"] and cls.model_config["extra"] == "forbid", _name(cls)


def check_documented(cls: type[SubModel]) -> None:
    """A summary for ``lptfoam models``, and a unit and a meaning for every parameter."""
    assert cls.summary, f"{_name(cls)} has no summary"
    for p in cls.parameters():
        assert p.unit and p.meaning, (cls.of_type, p)


def check_template_name(cls: type[SubModel]) -> None:
    """The template is ``submodels/<family>/<type>.j2``."""
    assert cls.template() == f"submodels/{cls.family}/{cls.of_type}.j2", _name(cls)


def check_solvers(cls: type[SubModel]) -> None:
    """Read by at least one of the three solvers (and only by them)."""
    assert cls.solvers, cls.of_type
    assert cls.solvers <= ALL_SOLVERS, f"{_name(cls)}: unknown solvers {cls.solvers - ALL_SOLVERS}"


def check_proof(cls: type[SubModel]) -> None:
    """A text the solver log shows when OpenFOAM constructs the type."""
    assert proof_text(cls), f"{_name(cls)}: no log text proves it"


def check_drag_law(cls: type[SubModel]) -> None:
    """A dense drag law (an advisor candidate) brings lptfoam's formula of it."""
    if issubclass(cls, DragModel) and cls.dense:
        assert cls.law is not None, f"{_name(cls)}: dense, but no law to compare with Koch-Hill"


STATIC_CHECKS: tuple[Callable[[type[SubModel]], None], ...] = (
    check_registered, check_parameter_object, check_documented, check_template_name,
    check_solvers, check_proof, check_drag_law,
)  # fmt: skip


def check_sub_model(cls: type[SubModel]) -> None:
    """Every check that needs only the class (:data:`STATIC_CHECKS`), in order."""
    for check in STATIC_CHECKS:
        check(cls)


def check_template_exists(cls: type[SubModel], folders: Iterable[str | Path]) -> None:
    """The type's template is in one of the template ``folders``."""
    dirs = [Path(f) for f in folders]
    assert any((f / cls.template()).is_file() for f in dirs), (
        f"{_name(cls)}: {cls.template()} in none of {', '.join(map(str, dirs))}"
    )


def check_written(
    cls: type[SubModel], cloud: Mapping[str, Any], where: Mapping[str, str] | None = None
) -> None:
    """The parsed cloud dictionary names the type where its family's slot says OpenFOAM reads
    it (``where`` binds placeholders of the slot, e.g. ``{"patch": "walls"}``)."""
    slot = FAMILIES[cls.family].slot
    found = located(cls.family, cloud, where)
    assert any(_names(v, cls.of_type) for v in found), (
        f"{cls.of_type} not written where OpenFOAM reads it ({slot}: {found!r})"
    )


def check_log_proves(cls: type[SubModel], log: str) -> None:
    """The solver log shows OpenFOAM constructed the type."""
    proof = proof_text(cls)
    assert proof is not None
    assert proof in log, f"{proof!r} not in the solver log:\n{log[-3000:]}"


# ------------------------------------------------------------------------ reading a slot

_PART = re.compile(r"^(?:<([^<>]*)>)?([^<>]*)$")


def located(
    family: str, cloud: Mapping[str, Any], where: Mapping[str, str] | None = None
) -> list[Any]:
    """The values at ``family``'s slot in a parsed cloud dictionary.

    A slot is a dotted path; its first key may lie deeper (``injectionModels`` is under
    ``subModels``). ``<x>`` in a key stands for the value of family ``x``'s slot
    (``<packing>Coeffs``; ``<a|b>`` for both), for ``where[x]``, or else for every entry.
    """
    slot = FAMILIES[family].slot
    if "/" in slot:
        raise ValueError(f"{family} is not in the cloud dictionary ({slot})")
    nodes: list[Any] = [cloud]
    for depth, part in enumerate(slot.split(".")):
        deeper: list[Any] = []
        for node in nodes:
            table = _as_table(node)
            if table is None:
                continue
            for key in _keys(part, table, cloud, where or {}):
                if key in table:
                    deeper.append(table[key])
                elif depth == 0:
                    deeper += _search(table, key)
        nodes = deeper
    return nodes


def _keys(part: str, table: Mapping[str, Any], cloud: Mapping[str, Any],
          where: Mapping[str, str]) -> list[str]:  # fmt: skip
    m = _PART.match(part)
    assert m is not None, part
    placeholder, rest = m.groups()
    if placeholder is None:
        return [rest]
    if placeholder in where:
        return [where[placeholder] + rest]
    names = placeholder.split("|")
    if all(n in FAMILIES for n in names):
        return [f"{v}{rest}" for n in names for v in located(n, cloud) if isinstance(v, str)]
    return [k for k in table if k.endswith(rest)]


def _as_table(node: Any) -> Mapping[str, Any] | None:
    """A dictionary, or OpenFOAM's list of named dictionaries ``( name { ... } ... )``."""
    if isinstance(node, Mapping):
        return node
    if isinstance(node, list | tuple) and all(
        isinstance(x, tuple) and len(x) == 2 and isinstance(x[0], str) for x in node
    ):
        return dict(node)
    return None


def _search(table: Mapping[str, Any], key: str) -> list[Any]:
    """The values of ``key`` in the nearest sub-dictionaries that hold it."""
    level = [table]
    while level:
        hits = [t[key] for t in level if key in t]
        if hits:
            return hits
        level = [v for t in level for v in t.values() if isinstance(v, Mapping)]
    return []


def _names(value: Any, of_type: str) -> bool:
    """Does a slot's value name ``of_type``: the word itself, a key of a dictionary of models,
    or the first word of an entry like ``semiImplicit 1``?"""
    if isinstance(value, Mapping):
        return of_type in value
    if isinstance(value, list | tuple):
        return bool(value) and value[0] == of_type
    return bool(value == of_type)
