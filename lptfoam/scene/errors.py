"""Scene errors: every pydantic problem as one ``(field, message)`` pair, with did-you-mean."""

from __future__ import annotations

import difflib
import re
import types
import typing
from typing import Annotated, Any, Union

from pydantic import BaseModel, ValidationError

from lptfoam.models import registry as _catalogue
from lptfoam.models.regions import Box, Cylinder
from lptfoam.scene.base import PATTERN_TEXT
from lptfoam.scene.schema import Scene


class SceneError(ValueError):
    """A scene that cannot be used; ``problems`` lists ``(field, message)`` pairs."""

    def __init__(self, source: str, problems: list[tuple[str, str]]):
        self.source = source
        self.problems = problems
        lines = [f"{source}: invalid scene ({len(problems)} problem(s))"]
        lines += [f"  {loc}: {msg}" for loc, msg in problems]
        super().__init__("\n".join(lines))


def _unwrap(tp: Any) -> Any:
    """Strip Annotated/Optional layers from a type annotation."""
    while True:
        origin = typing.get_origin(tp)
        if origin is Annotated:
            tp = typing.get_args(tp)[0]
        elif origin in (Union, types.UnionType):
            args = [a for a in typing.get_args(tp) if a is not type(None)]
            if len(args) == 1:
                tp = args[0]
            else:
                return tp
        else:
            return tp


def _allowed_keys(loc: tuple[Any, ...]) -> list[str] | None:
    """Field names valid at the parent of ``loc`` (for did-you-mean), or None if unknown."""
    tp: Any = Scene
    for part in loc[:-1]:
        tp = _unwrap(tp)
        origin = typing.get_origin(tp)
        if isinstance(part, int) and origin is list:
            tp = typing.get_args(tp)[0]
            continue
        if origin in (Union, types.UnionType):
            members = [_unwrap(a) for a in typing.get_args(tp)]
            match = [
                m
                for m in members
                if isinstance(m, type)
                and issubclass(m, BaseModel)
                and any(part in typing.get_args(f.annotation) for f in m.model_fields.values())
            ]
            if not match:
                return None
            tp = match[0]
            continue
        if isinstance(tp, type) and issubclass(tp, BaseModel) and isinstance(part, str):
            if part not in tp.model_fields:
                return None
            tp = tp.model_fields[part].annotation
            continue
        return None
    tp = _unwrap(tp)
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return list(tp.model_fields)
    return None


def _tags() -> frozenset[str]:
    """Discriminator tags pydantic inserts into error locations (never field names): its own,
    the region shapes' and every catalogue type's ``type`` or ``kind``."""
    tags = {"function-after", "function-before", "function-wrap", "tagged-union", Box.shape,
            Cylinder.shape}  # fmt: skip
    for by_type in _catalogue.REGISTRY.values():
        for cls in by_type.values():
            tags |= {str(v) for k, v in cls.tags().items() if k in ("type", "kind")}
    return frozenset(tags)


_TAGS = _tags()


def _loc_str(loc: tuple[Any, ...]) -> str:
    out = ""
    for k, part in enumerate(loc):
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in _TAGS and _tag_follows(loc[:k]):
            continue  # a discriminator tag pydantic inserts into the location
        else:
            out += ("." if out else "") + str(part)
    return out or "(scene)"


def _tag_follows(parent: tuple[Any, ...]) -> bool:
    """True when the item at ``parent`` is a discriminated union (the next part is a tag)."""
    if not parent:
        return False
    last = parent[-1]
    return isinstance(last, int) or last in (
        "size_distribution",
        "region",
        "particle_stress",
        "correction_limiting",
        "time_scale",
        "function-before",
        "function-after",
        "function-wrap",
    )


FIELD_PREFIX = re.compile(
    r"^((?:model|injection|domain|fluid|particles|run)[\w\[\]\.]*): (.*)$", re.S
)


SUB_FIELD = re.compile(r"^(([a-z_]+)(?:\[\d+\])?(?:\.[a-z_]+)*): (.*)$", re.S)


def _problems(err: ValidationError) -> list[tuple[str, str]]:
    problems = []
    for e in err.errors(include_url=False):
        loc = tuple(e["loc"])
        msg = e["msg"]
        if e["type"] == "extra_forbidden":
            allowed = _allowed_keys(loc) or []
            close = difflib.get_close_matches(str(loc[-1]), allowed, n=1)
            msg = "unknown key"
            if close:
                msg += f"; did you mean {close[0]!r}?"
            if allowed:
                msg += f" (valid: {', '.join(allowed)})"
        elif e["type"] == "missing":
            msg = "required field is missing"
        elif e["type"] == "string_pattern_mismatch":
            text = PATTERN_TEXT.get(str(e.get("ctx", {}).get("pattern")), "a name")
            msg = f"must be {text} (got {e['input']!r})"
        elif (
            "input" in e
            and e["type"] not in ("model_type", "dict_type")
            and not isinstance(e["input"], dict)
        ):
            shown = repr(e["input"])
            if len(shown) > 60:
                shown = shown[:57] + "..."
            msg = f"{msg} (got {shown})"
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, ") :]
        where = _loc_str(loc)
        named = FIELD_PREFIX.match(msg)
        if named and where == "(scene)":
            where, msg = named.group(1), named.group(2)
        else:  # "size: ..." from a validator of the table at loc names one of its keys
            sub = SUB_FIELD.match(msg)
            if sub and sub.group(2) in (_allowed_keys((*loc, "")) or ()):
                where, msg = f"{where}.{sub.group(1)}", sub.group(3)
        problems.append((where, msg))
    return problems
