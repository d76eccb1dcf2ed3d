"""Generate docs/sweep-format.md from the sweep file's schema, so the reference never drifts.

``python -m lptfoam.sweep.docs > docs/sweep-format.md``; a test keeps the file in step. The
key tables come from the pydantic models' JSON schema (types, limits, defaults, docs), the
expression section from :mod:`lptfoam.sweep.expr`'s functions and limits, and the sbatch
options from :mod:`lptfoam.sweep.sbatch`'s allow-list.
"""

from __future__ import annotations

import json
from typing import Any

from pydantic import BaseModel

from lptfoam.sweep import expr as E
from lptfoam.sweep.sbatch import ALLOWED, REFUSED
from lptfoam.sweep.schema import COSTS, DESIGN_KINDS, SECTIONS
from lptfoam.sweep.values import MAX_SPACED

INTRO = """\
# Sweep file format

A sweep file (TOML) makes many cases from one base scene: the **axes** say which fields vary
and over which values, the **design** how the axes combine, **derived** parameters are
computed from them, the **metrics** are collected from each finished case, and an optional
**reference** turns each case into an error against its cost (the report's Pareto front and
the cheapest setting within a tolerance). Run it with `lptfoam sweep run SWEEP_FILE`
(`--backend slurm` for job arrays, `--dry-run` to see what would run); examples:
`cases/sweeps/*.toml`.

Every key is checked before anything is written: unknown keys are errors (with the nearest
valid key), every case's scene is built and validated (`docs/scene-format.md`), and each
problem names its axis, derived parameter or table. Numbers must be numbers (`"1"` and
`true` are not).

This page is generated from the schema (`python -m lptfoam.sweep.docs > docs/sweep-format.md`);
a test keeps it in step.

**A sweep file is code.** Whoever runs a sweep file someone else wrote runs what it asks for:
its cases, the OpenFOAM entries it sets (values checked: numbers and OpenFOAM words only) and,
on Slurm, the job script. Shell lines (`[slurm] setup`) and the program each array task runs
(`[slurm] python`) are refused unless the file sets `allow_shell = true`; read those lines,
which `lptfoam sweep run --dry-run` and `lptfoam sweep status` print, before running it."""

EXAMPLE = """\
```toml
name = "settling-dt"
scene = "../settling-column.toml"      # or an inline [scene] table

[set]                                  # changes applied to every case
"run.end_time" = 0.02

[axes.dt]                              # a scene field ...
field = "run.time_step"
values = [1e-4, 3e-4, 1e-3]            # or linspace / logspace = [first, last, count]

[axes.maxco]                           # ... or a raw entry of the generated case
field = "foam:constant/kinematicCloudProperties:solution/maxCo"
values = [0.3]

[derived.steps]                        # computed from the axes
expr = "0.02 / dt"

[[design]]                             # optional; default: the grid of all axes
kind = "grid"
axes = ["dt", "maxco"]

[metrics]                              # paths into the case's metrics.json, or formulas
w_end = "series.mean_velocity[-1][2]"
drop = { expr = "q.terminal_velocity * 0.02" }

[reference]
metric = "w_end"
case = { dt = "min" }
tolerance = 0.01
cost = "cpu_time"

[execution]
n_procs = 1

[slurm]
time = "00:10:00"
throttle = 4
extra = ["--mem=2G"]
```"""

SET_TEXT = (
    'Changes applied to every case before the axes: `"FIELD" = value`, FIELD a field path '
    'as for an axis (quoted: it holds dots), e.g. `"run.end_time" = 0.02` or '
    '`"foam:system/controlDict:writeFormat" = "binary"`. An axis or derived parameter may '
    "set the same field again (it wins); two axes may not."
)

SECTION_TEXT: dict[str, str] = {
    "top level": "Keys at the top of the file (before any table).",
    "[axes.NAME]": (
        "One table per swept parameter; NAME is a plain name (a letter, then letters, digits "
        "or `_`) that formulas and the report use. **Field paths**: a dotted scene path "
        "(`particles.diameter`, `injection[0].volume_fraction`, "
        "`domain.patches[inlet].velocity`: `[inlet]` picks the list element named `inlet`), "
        "`foam:FILE:KEY/SUBKEY` for an existing entry of a generated file under `system/`, "
        "`constant/` or `0/` (only values the case formatter writes: numbers, vectors, "
        "OpenFOAM words), or `n_procs` (the case's MPI ranks). The same paths are the keys of "
        "`[set]`.\n\n**Axis kinds** (give one): `values` (a list, any TOML values), "
        f"`linspace` / `logspace` (`[first, last, count]`, count up to {MAX_SPACED}), or "
        "`range` (`[low, high]`, for random and lhs designs only, with `scale` and "
        "`integer`). An axis without `field` is a parameter that derived values or metrics "
        "read."
    ),
    "[derived.NAME]": (
        'Computed for each case from its axes and the derived parameters above it (`NAME = "'
        'formula"` is short for `expr`); with `field` it sets that field like an axis. The plan '
        "quantities `q.*` are not known yet here (use them in metrics and the reference)."
    ),
    "[[design]]": (
        f"How axes combine: kinds {', '.join(DESIGN_KINDS)}. Blocks combine as a product, "
        "the first varying slowest; axes in no block form one more grid block after them. "
        "`random` and `lhs` sample each axis's `range` (or pick from its values) with "
        "`numpy.random.default_rng(seed)`: the same file always gives the same cases. At "
        "most 100000 cases."
    ),
    "[metrics.NAME]": (
        'Collected from each case that ran: `NAME = "path"` into its metrics.json '
        '(`lptfoam report` writes it; e.g. `mass_final`), `NAME = { expr = "..." }` a '
        "formula of the parameters, `q.*` (the plan's quantities) and the metrics above it, "
        'or `metrics = ["mass_final", ...]` for paths named as themselves.'
    ),
    "[reference]": (
        "The value each case's metric is compared with (give one of `value`, `expr`, "
        f"`case`); costs: {', '.join(COSTS)}."
    ),
    "[execution]": "How each case runs, on either backend.",
    "[slurm]": (
        "The Slurm backend: one job array per n_procs, one array task per case, each task "
        "`python -m lptfoam.sweep.task` (the script is printed by `--dry-run`). `setup` and "
        "`python` need `allow_shell = true` at the top of the file."
    ),
}


def _plain(s: dict[str, Any]) -> dict[str, Any]:
    """A property's schema without the ``null`` of an optional key."""
    options = [x for x in s.get("anyOf", []) if x.get("type") != "null"]
    return {**s, **options[0]} if len(options) == 1 else s


def _type(s: dict[str, Any]) -> str:
    s = _plain(s)
    if "enum" in s:
        return " \\| ".join(f'`"{v}"`' for v in s["enum"])
    if "anyOf" in s:
        return " or ".join(_type(x) for x in s["anyOf"] if x.get("type") != "null")
    if "$ref" in s:
        return "table"
    kind = str(s.get("type"))  # "None" where a schema has no type, as the table printed it
    if s.get("format") and kind in ("string", "array"):
        return str(s["format"])
    if kind == "array":
        inner = _type(s["items"]) if s.get("items") else "values"
        return f"list of {inner}"
    if kind == "object":
        extra = s.get("additionalProperties")
        return "tables" if isinstance(extra, dict) and "$ref" in extra else "table"
    return {"number": "number", "integer": "integer", "boolean": "true/false"}.get(kind, kind)


def _allowed(s: dict[str, Any]) -> str:
    s = _plain(s)
    out = []
    for key, sym in (("minimum", ">="), ("exclusiveMinimum", ">"), ("maximum", "<="),
                     ("minItems", "items >="), ("maxItems", "items <="),
                     ("maxLength", "length <=")):  # fmt: skip
        if key in s:
            out.append(f"{sym} {s[key]}")
    pattern = s.get("pattern") or (s.get("items") or {}).get("pattern")
    if pattern:
        core = pattern.removeprefix("^").removesuffix("$")
        if core.startswith("(?:") and core.endswith(")"):
            core = core[3:-1]
        out.append(_cell(f"`{core}`"))
    return ", ".join(out)


def _default(name: str, s: dict[str, Any], required: list[str]) -> str:
    if name in required:
        return "**required**"
    if "default" not in s:  # a table of its own defaults, or an empty list or table
        return "(its defaults)" if "$ref" in _plain(s) else "(empty)"
    if s["default"] is None:
        return "none"
    return _cell(f"`{json.dumps(s['default'])}`")


def _cell(text: str) -> str:
    """Text for a markdown table cell."""
    return text.replace("|", "\\|")


def _table(model: type[BaseModel]) -> list[str]:
    schema = model.model_json_schema(by_alias=True)
    required = schema.get("required", [])
    lines = ["| key | type | allowed | default | meaning |", "|---|---|---|---|---|"]
    for name, s in schema["properties"].items():
        desc = _cell(s.get("description") or "")
        lines.append(
            f"| `{name}` | {_type(s)} | {_allowed(s)} | {_default(name, s, required)} | {desc} |"
        )
    return lines


def _expressions() -> list[str]:
    return [
        "## Expressions",
        "",
        "Derived parameters, metric formulas and `reference.expr` are expressions of a small, "
        "safe language: numbers, strings, the names known there, `q.NAME` (the plan's "
        "quantities, as `lptfoam advise` shows them), `+ - * / // % **`, comparisons, "
        "`and` / `or` / `not`, `a if c else b` and list literals (vectors, element-wise with "
        "a scalar or a vector of the same length). Nothing else: no attributes of Python "
        "objects, no imports, no calls but these functions: "
        + ", ".join(f"`{f}`" for f in sorted(E.FUNCTIONS))
        + "; constants: "
        + ", ".join(f"`{c}` = {v:g}" for c, v in E.CONSTANTS.items())
        + ".",
        "",
        "Every expression has a bounded cost (a sweep file may come from anyone); each limit "
        "refuses the expression with a message that names it:",
        "",
        f"- at most {E.MAX_LENGTH} characters;",
        f"- exponents up to {E.MAX_EXPONENT}, integers up to {E.MAX_INT_BITS} bits while "
        "computing (`10**400` is refused before it is computed);",
        f'- strings up to {E.MAX_STRING} characters (`"a" * 10**8` is refused before it is '
        f"built); `%` formats with widths and precisions up to {E.MAX_FORMAT_WIDTH}, no `*`;",
        f"- `round(x, n)` with abs(n) up to {E.MAX_ROUND_DIGITS};",
        f"- {E.TIME_LIMIT:g} s of wall time per evaluation;",
        f"- a result must fit a dictionary value: integers up to {E.MAX_INT} (64 bits), "
        "finite floats (inf and nan are refused).",
    ]


def _sbatch() -> list[str]:
    lines = [
        "## [slurm] extra: the sbatch options a sweep file may add",
        "",
        "Each entry is one option, `--name=value` or `--name` for a flag; the value must match "
        "the pattern (the formats of `man sbatch`, Slurm 22.05). Any other option is refused; "
        "these with their reason:",
        "",
    ]
    lines += [f"- `--{name}`: {why}" for name, why in REFUSED.items()]
    lines += ["", "| option | value | meaning |", "|---|---|---|"]
    for name, opt in ALLOWED.items():
        if opt.value is None:
            value = "(flag)"
        else:
            value = _cell(f"`{opt.value}`") + (" or none" if opt.optional else "")
        lines.append(f"| `--{name}` | {value} | {_cell(opt.doc)} |")
    return lines


def markdown() -> str:
    lines = [INTRO, "", EXAMPLE]
    for title, model in SECTIONS:
        lines += ["", f"## {title}", "", SECTION_TEXT[title], ""]
        lines += _table(model)
        if title == "top level":
            lines += ["", "## [set]", "", SET_TEXT]
        if title == "[derived.NAME]":
            lines += ["", *_expressions()]
        if title == "[slurm]":
            lines += ["", *_sbatch()]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(markdown(), end="")
