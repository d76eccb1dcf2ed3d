"""Shared pieces of the scene schema: the strict base model, names and number types, and the
choices the catalogue offers (built from its registry, so a new type needs no edit here)."""

from __future__ import annotations

import functools
import operator
from collections.abc import Callable
from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, Field

from lptfoam.models import registry as _catalogue
from lptfoam.models.base import WORD_PATTERN, SubModel, as_type_table

FACES = ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")
NAME_PATTERN = r"^[A-Za-z][A-Za-z0-9_.-]*$"
# pydantic matches these with Rust's regex, where `$` is the end of the text (a trailing
# newline fails); never reuse them with Python's `re.match`, where `$` also matches before one
PATTERN_TEXT = {
    WORD_PATTERN: "a plain name: a letter, then letters, digits or '_'",
    NAME_PATTERN: "a name: a letter, then letters, digits, '_', '.' or '-'",
}

Face = Literal["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"]
Vec3 = tuple[float, float, float]


def _classes(family: str, keep: Callable[[type[SubModel]], bool] | None) -> list[type[SubModel]]:
    return [c for c in _catalogue.REGISTRY[family].values() if keep is None or keep(c)]


def one_of(family: str, keep: Callable[[type[SubModel]], bool] | None = None) -> Any:
    """``Literal`` of the type names of ``family`` (those ``keep`` accepts), in catalogue
    order: a scene key that names a type."""
    return Literal[tuple(c.of_type for c in _classes(family, keep))]


def tagged(
    family: str,
    tag: str = "type",
    keep: Callable[[type[SubModel]], bool] | None = None,
    by_name: bool = True,
) -> Any:
    """The classes of ``family`` (those ``keep`` accepts) as one union, told apart by the field
    ``tag``; ``by_name``: a bare name stands for ``{ type = name }``."""
    classes = _classes(family, keep)
    union: Any = classes[0]
    if len(classes) > 1:  # X | Y | ..., as the schema would spell it
        union = Annotated[functools.reduce(operator.or_, classes), Field(discriminator=tag)]
    return Annotated[union, BeforeValidator(as_type_table)] if by_name else union
