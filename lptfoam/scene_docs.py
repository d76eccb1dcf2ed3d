"""Generate docs/scene-format.md from the scene schema, so the reference never drifts."""

from __future__ import annotations

import typing
from typing import Any

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from lptfoam import scene as S

SECTIONS: list[tuple[str, type[BaseModel], str]] = [
    ("top level", S.Scene, "Keys at the top of the file."),
    ("[domain]", S.Domain, "An axis-aligned box meshed by blockMesh with uniform cells."),
    ("[[domain.patches]]", S.Patch,
     "One table per patch. Every one of the six box faces (xmin ... zmax) must belong to exactly "
     "one patch. Kinds: `wall` (no-slip), `inlet` (fixed velocity), `outlet` (fixed pressure), "
     "`symmetry`, `empty` (the two faces of a 2-D direction, which must have one cell). "
     "`particles` defaults to `escape` on inlets and outlets and `rebound` elsewhere."),
    ("[fluid]", S.Fluid, "The carrier fluid: incompressible and Newtonian."),
    ("[particles]", S.Particles, "The dispersed phase. Give `diameter` or a `size_distribution`."),
    ("[particles.size_distribution], type = \"fixedValue\"", S.FixedSize, ""),
    ("[particles.size_distribution], type = \"normal\"", S.NormalSize,
     "Normal distribution truncated to [min, max]."),
    ("[particles.size_distribution], type = \"uniform\"", S.UniformSize, ""),
    ("[particles.size_distribution], type = \"RosinRammler\" or \"massRosinRammler\"",
     S.RosinRammlerSize, "Rosin-Rammler distribution truncated to [min, max]."),
    ("[[injection]], kind = \"fill\"", S.FillInjection,
     "Parcels placed at t = 0 in a box region at a particle volume fraction."),
    ("[[injection]] region", S.Box, "The `region` of a fill injection (inline table)."),
    ("[[injection]], kind = \"patch\"", S.PatchInjection,
     "Parcels injected through a patch at a particle mass flow rate."),
    ("[run]", S.RunControl, "Time controls and output."),
    ("[model]", S.ModelOverrides,
     "Optional. Every key overrides one decision of the advisor (`lptfoam advise` shows them "
     "and says when it disagrees)."),
]  # fmt: skip


def _type_name(tp: Any) -> str:
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin is typing.Annotated:
        return _type_name(args[0])
    if origin is typing.Literal:
        return " \\| ".join(f"`{a!r}`".replace("'", '"') for a in args)
    if origin in (typing.Union, __import__("types").UnionType):
        parts = [_type_name(a) for a in args if a is not type(None)]
        return " or ".join(parts)
    if origin in (list, tuple):
        inner = sorted({_type_name(a) for a in args if a is not Ellipsis})
        return f"{origin.__name__} of {', '.join(inner)}"
    if isinstance(tp, type):
        if issubclass(tp, BaseModel):
            return "table"
        return {"float": "number", "int": "integer", "str": "string"}.get(tp.__name__, tp.__name__)
    return str(tp)


def _constraints(info: Any) -> str:
    out = []
    for m in info.metadata:
        for attr, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<="),
                          ("min_length", "min length"), ("pattern", "pattern")):  # fmt: skip
            v = getattr(m, attr, None)
            if v is not None:
                out.append(f"{sym} {v}")
    ann = info.annotation
    for a in typing.get_args(ann):
        for m in getattr(a, "__metadata__", ()):
            for attr, sym in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
                v = getattr(m, attr, None)
                if v is not None:
                    out.append(f"{sym} {v}")
    return ", ".join(out)


def _default(info: Any, model_name: str) -> str:
    if info.is_required():
        return "**required**"
    d = info.default
    if d is PydanticUndefined:
        return ""
    if d is None:
        return "advisor decides" if model_name == "ModelOverrides" else "none"
    if isinstance(d, BaseModel):
        return "(empty)"
    if isinstance(d, tuple):
        return "[" + ", ".join(str(x) for x in d) + "]"
    return f"`{d!r}`".replace("'", '"')


def markdown() -> str:
    lines = [
        "# Scene file format",
        "",
        "A scene is a TOML file. **SI units throughout**: metres, seconds, kilograms, pascals "
        "(dynamic viscosity in Pa s, density in kg/m3, mass flow in kg/s). Unknown keys are errors "
        "(with a suggestion of the nearest valid key); every value is checked against the range "
        "below before anything is written. Names that reach OpenFOAM dictionaries (patch names, "
        "the fluid name) must be plain words: a letter, then letters, digits or `_`.",
        "",
        "Examples: `cases/settling-column.toml`, `cases/aerosol-duct.toml`, "
        "`cases/collision-box.toml`.",
        "",
        "This page is generated from the schema (`python -m lptfoam.scene_docs > "
        "docs/scene-format.md`); a test keeps it in step.",
    ]
    for title, model, intro in SECTIONS:
        lines += ["", f"## {title}", ""]
        if intro:
            lines += [intro, ""]
        lines += ["| key | type | allowed | default | meaning |", "|---|---|---|---|---|"]
        for name, info in model.model_fields.items():
            ann = info.annotation
            if typing.get_origin(ann) is typing.Literal and len(typing.get_args(ann)) == 1:
                continue  # a discriminator already named in the section title
            desc = (info.description or "").replace("|", "\\|")
            lines.append(
                f"| `{name}` | {_type_name(info.annotation)} | {_constraints(info)} | "
                f"{_default(info, model.__name__)} | {desc} |"
            )
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(markdown(), end="")
