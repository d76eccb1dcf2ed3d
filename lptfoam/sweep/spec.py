"""The sweep file: a base scene, axes, a design, derived parameters, metrics and a reference.

See ``docs/sweep-format.md`` for the format. :func:`load_sweep` reads the file, checks each
table against its schema (:mod:`lptfoam.sweep.schema`), then checks the tables against each
other (names, designs, formulas) and lists every problem with where it is; after it,
:mod:`lptfoam.sweep.scenes` builds every case of the design through
:func:`lptfoam.scene.parse_scene` before anything is written.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import os
import re
import tomllib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from lptfoam.sweep import expr as E
from lptfoam.sweep.errors import SweepError
from lptfoam.sweep.problems import validation_problems
from lptfoam.sweep.schema import (
    Axis,
    Block,
    Derived,
    Execution,
    Metric,
    Reference,
    SlurmOptions,
    SweepFile,
)
from lptfoam.sweep.targets import Target, check_foam_value, parse_target
from lptfoam.tomlio import read_toml

NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*\Z")
RESERVED = {"q", "case_id", "index", "n_procs", *E.CONSTANTS, *E.FUNCTIONS}
Add = Callable[[str, str], None]  #: records one problem: (where, message)


@dataclass
class Sweep:
    """A checked sweep file (its cases come from :func:`lptfoam.sweep.cases.build_cases`)."""

    name: str
    source: str
    text: str
    base: dict[str, Any]
    base_source: str
    sets: list[tuple[Target, Any]]
    axes: dict[str, Axis]
    derived: dict[str, Derived]
    blocks: list[Block]  #: the file's [[design]] blocks, then a grid of the axes in none
    metrics: dict[str, Metric]
    reference: Reference | None
    execution: Execution
    slurm: SlurmOptions
    description: str = ""
    allow_shell: bool = False
    #: where a relative ``domain.mesh`` starts: (the base scene's folder, for its own value;
    #: the sweep file's folder, for a value the sweep sets); see cases.build_scene
    mesh_dirs: tuple[str, str] = ("", "")

    def digest(self) -> str:
        """A hash of everything that decides the cases and what is collected from them."""
        blob = json.dumps({"text": self.text, "base": self.base}, sort_keys=True, default=str)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    def spec_dict(self) -> dict[str, Any]:
        """What the task runner and the report need (stored in the sweep folder's manifest)."""
        return {
            "name": self.name,
            "description": self.description,
            "source": self.source,
            "base_source": self.base_source,
            "mesh_dirs": list(self.mesh_dirs),
            "axes": {
                a.name: {"field": str(a.field) if a.field else None, "label": a.label}
                for a in self.axes.values()
            },
            "derived": {
                d.name: {
                    "field": str(d.field) if d.field else None,
                    "expr": d.expr,
                    "label": d.label,
                }
                for d in self.derived.values()
            },
            "metrics": {m.name: m.model_dump() for m in self.metrics.values()},
            "reference": self.reference.model_dump() if self.reference is not None else None,
            "execution": self.execution.model_dump(),
            "slurm": self.slurm.model_dump(),
            "allow_shell": self.allow_shell,
        }


def load_sweep(path: str | Path) -> Sweep:
    """Read and check a sweep file; raises :class:`SweepError` listing every problem."""
    path = Path(path)
    text, data = read_toml(path, SweepError)
    return parse_sweep(data, str(path), text=text, base_dir=path.parent)


def parse_sweep(
    data: dict[str, Any],
    source: str = "<sweep>",
    *,
    text: str | None = None,
    base_dir: str | Path = ".",
) -> Sweep:
    """Check a sweep mapping (see :func:`load_sweep`)."""
    try:
        f = SweepFile.model_validate(data)
    except ValidationError as err:
        raise SweepError(source, validation_problems(err, data)) from None
    problems: list[tuple[str, str]] = []
    base, base_source, scene_dir = _base_scene(problems, f.scene, Path(base_dir), source)
    sets = _sets(problems, f.sets)
    blocks = _check(problems, f, sets)
    if problems:
        raise SweepError(source, problems)
    return Sweep(
        name=f.name,
        source=source,
        text=text if text is not None else json.dumps(data, sort_keys=True, default=str),
        base=base,
        base_source=base_source,
        mesh_dirs=(scene_dir, str(Path(base_dir).resolve())),
        sets=sets,
        axes=f.axes,
        derived=f.derived,
        blocks=blocks,
        metrics=f.metrics,
        reference=f.reference,
        execution=f.execution,
        slurm=f.slurm,
        description=f.description,
        allow_shell=f.allow_shell,
    )


# ----------------------------------------------------------------------------- one file


def _base_scene(
    problems: list[tuple[str, str]], raw: str | dict[str, Any], base_dir: Path, source: str
) -> tuple[dict[str, Any], str, str]:
    """The base scene mapping, where it came from, and the folder its relative paths start
    from (the scene file's real folder, as :func:`lptfoam.scene.load_scene` takes it; the
    sweep file's for an inline ``[scene]``)."""
    if isinstance(raw, dict):
        return raw, f"{source} [scene]", str(base_dir.resolve())
    p = Path(raw).expanduser()
    if not p.is_absolute():
        p = base_dir / p
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
        return data, os.path.normpath(p), str(p.resolve().parent)
    except OSError as exc:
        problems.append(("scene", f"cannot read {p}: {exc.strerror}"))
    except UnicodeDecodeError:
        problems.append(("scene", f"{p}: not a UTF-8 text file"))
    except (RecursionError, tomllib.TOMLDecodeError) as exc:
        problems.append(("scene", f"{p}: {exc}"))
    return {}, "", ""


def _sets(problems: list[tuple[str, str]], raw: dict[str, Any]) -> list[tuple[Target, Any]]:
    sets = []
    for key, value in raw.items():
        try:
            t = parse_target(key)
        except ValueError as exc:
            problems.append((f"set.{key}", str(exc)))
            continue
        if t.kind == "foam":
            try:
                check_foam_value(value)
            except ValueError as exc:
                problems.append((f"set {t}", str(exc)))
                continue
        sets.append((t, value))
    return sets


def _check(
    problems: list[tuple[str, str]], f: SweepFile, sets: list[tuple[Target, Any]]
) -> list[Block]:
    """The checks across tables; returns the design's blocks (the implicit grid included)."""

    def add(where: str, msg: str) -> None:
        problems.append((where, msg))

    for ax in f.axes.values():
        if not NAME_RE.fullmatch(ax.name) or ax.name in RESERVED:
            add(
                ax.where,
                "an axis name must be a letter, then letters, digits or '_', and "
                f"not one of {', '.join(sorted(RESERVED))}",
            )
    _check_derived(add, f)
    blocks = _check_design(add, f)
    _check_metrics(add, f)
    _check_reference(add, f)
    targets: dict[str, str] = {str(t): "[set]" for t, _ in sets}
    owners: list[Axis | Derived] = [*f.axes.values(), *f.derived.values()]
    for owner in owners:
        if owner.field is not None:
            prev = targets.get(str(owner.field))
            if prev is not None and prev != "[set]":
                add(owner.where, f"field {owner.field} is also set by {prev}")
            targets[str(owner.field)] = owner.where
    used: set[str] = set()
    for text in [d.expr for d in f.derived.values()] + [m.expr for m in f.metrics.values()]:
        if text:
            used |= E.names(text)
    for a in f.axes.values():
        if a.field is None and a.name not in used:
            add(a.where, "sets no field and no derived parameter or metric uses it")
    if not f.axes:
        add("axes", "a sweep needs at least one axis ([axes.NAME] with field and values)")
    if f.slurm.setup and not f.allow_shell:
        add(
            "slurm.setup",
            "shell lines that every array task runs: a shared sweep file "
            "could run anything with them; refused unless the file also sets "
            "allow_shell = true at the top (read them first)",
        )
    if f.slurm.python and not f.allow_shell:
        add(
            "slurm.python",
            "the program every array task runs: refused unless the file "
            "also sets allow_shell = true at the top (read it first)",
        )
    return blocks


def _check_derived(add: Add, f: SweepFile) -> None:
    known = set(f.axes)
    for d in f.derived.values():
        if not NAME_RE.fullmatch(d.name) or d.name in RESERVED or d.name in f.axes:
            add(d.where, "a derived name must be a plain name, not reserved and not an axis name")
            continue
        used = E.names(d.expr)
        if "q" in used:
            add(
                d.where,
                "the plan quantities q.* are known only after the case is built; "
                "use them in [metrics] or [reference] expressions",
            )
        unknown = used - known - {"q"}
        if unknown:
            add(
                d.where,
                f"uses {', '.join(sorted(unknown))}: not an axis or an earlier "
                f"derived parameter (known: {', '.join(sorted(known)) or 'none'})",
            )
        known.add(d.name)


def _check_design(add: Add, f: SweepFile) -> list[Block]:
    axes = f.axes
    seen: dict[str, int] = {}
    for i, blk in enumerate(f.design):
        where = f"design[{i}] ({blk.kind})"
        for a in blk.axis_names:
            if a not in axes:
                close = difflib.get_close_matches(str(a), list(axes), n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                add(where, f"unknown axis {a!r}{hint}")
            elif a in seen:
                add(where, f"axis {a!r} is already in design[{seen[a]}]")
            else:
                seen[a] = i
        present = [axes[a] for a in blk.axis_names if a in axes]
        if blk.kind in ("random", "lhs"):
            for ax in present:
                if ax.range is None and not ax.levels:
                    add(ax.where, "a sampled axis needs 'range' = [low, high] or 'values'")
        elif blk.kind != "list":
            for ax in present:
                if not ax.levels:
                    add(
                        ax.where,
                        f"has no values ({_why_none(ax)}; give 'values', "
                        "'linspace' or 'logspace'; 'range' is for random and lhs "
                        "designs)",
                    )
        if blk.kind == "zip":
            lengths = {ax.name: len(ax.levels or []) for ax in present}
            if len(set(lengths.values())) > 1:
                add(
                    where,
                    "zipped axes must have equal lengths: "
                    + ", ".join(f"{a} has {n}" for a, n in lengths.items()),
                )
    rest = [a for a in axes if a not in seen]
    for a in rest:
        ax = axes[a]
        if not ax.levels:
            what = "'range' is for random and lhs designs" if ax.range else _why_none(ax)
            add(ax.where, f"has no values ({what}); give 'values', 'linspace' or 'logspace'")
    return [*f.design, *([Block(kind="grid", axes=rest)] if rest else [])]


def _why_none(ax: Axis) -> str:
    return "'values' is empty" if ax.values == [] else "none given"


def _check_metrics(add: Add, f: SweepFile) -> None:
    params = [*f.axes, *f.derived]
    earlier: set[str] = set()
    for m in f.metrics.values():
        if not NAME_RE.fullmatch(m.name) or m.name in RESERVED or m.name in params:
            add(m.where, "a metric name must be a plain name, not reserved and not a parameter")
            continue
        if m.expr is not None:
            unknown = E.names(m.expr) - set(params) - earlier - {"q"}
            if unknown:
                add(
                    m.where,
                    f"uses {', '.join(sorted(unknown))}: not a parameter, q.* or an earlier metric",
                )
        earlier.add(m.name)


def _check_reference(add: Add, f: SweepFile) -> None:
    ref = f.reference
    if ref is None:
        return
    params = [*f.axes, *f.derived]
    if ref.metric not in f.metrics:
        add(
            "reference.metric",
            f"must name one of the [metrics] "
            f"({', '.join(f.metrics) or 'none'}; got {ref.metric!r})",
        )
    if ref.expr is not None:
        unknown = E.names(ref.expr) - set(params) - set(f.metrics) - {"q"}
        if unknown:
            add(
                "reference.expr",
                f"uses {', '.join(sorted(unknown))}: not a parameter, a metric or q.*",
            )
    for k in ref.case or {}:
        if k not in params:
            add("reference.case", f"{k!r} is not a parameter ({', '.join(params)})")
