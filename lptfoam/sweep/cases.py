"""Points of the design -> cases: parameters, settings, deterministic names.

:func:`build_cases` evaluates the derived parameters and names every case.  Each case's scene
is built and checked by :mod:`.scenes` before any case is written; :mod:`.generate` writes one.
"""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

from lptfoam.sweep import expr as E
from lptfoam.sweep.design import design_points
from lptfoam.sweep.errors import SweepError
from lptfoam.sweep.targets import Target, check_foam_value, check_n_procs

if TYPE_CHECKING:  # the schema is the orchestrator's; a task builds its case without it
    from lptfoam.sweep.schema import Axis, Derived
    from lptfoam.sweep.spec import Sweep

PREFIX_MAX = 40


@dataclass
class CaseSpec:
    """One case of a sweep: everything needed to write it again, anywhere, at any time."""

    index: int
    case_id: str
    params: dict[str, Any]
    scene_sets: list[tuple[str, Any, str]] = field(default_factory=list)  # path, value, origin
    foam_sets: list[tuple[str, str, Any, str]] = field(default_factory=list)  # file, key, v, o
    n_procs: int = 1

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> CaseSpec:
        return cls(
            index=int(d["index"]),
            case_id=str(d["case_id"]),
            params=dict(d["params"]),
            scene_sets=[tuple(x) for x in d.get("scene_sets", [])],  # type: ignore[misc]
            foam_sets=[tuple(x) for x in d.get("foam_sets", [])],  # type: ignore[misc]
            n_procs=int(d.get("n_procs", 1)),
        )

    def describe(self, limit: int = 6) -> str:
        items = list(self.params.items())
        shown = ", ".join(f"{k}={short(v)}" for k, v in items[:limit])
        return f"case {self.index} ({shown}{', ...' if len(items) > limit else ''})"


def short(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, list | tuple):
        return "[" + ",".join(short(x) for x in v) + "]"
    return str(v)


def _prefix(params: dict[str, Any], axes: list[str]) -> str:
    bits = []
    for a in axes:
        v = params.get(a)
        text = short(v).replace("[", "").replace("]", "").replace(",", "x")
        bits.append(re.sub(r"[^A-Za-z0-9.+-]", "", f"{a}{text}"))
    prefix = "_".join(b for b in bits if b)[:PREFIX_MAX].rstrip("_.-")
    return prefix or "case"


def make_case_id(params: dict[str, Any], axes: list[str], settings: dict[str, Any]) -> str:
    """A readable prefix from the axis values plus a hash of every setting of the case."""
    blob = json.dumps(settings, sort_keys=True, default=str, separators=(",", ":"))
    return f"{_prefix(params, axes)}-{hashlib.sha1(blob.encode()).hexdigest()[:10]}"


def _base_digest(base: dict[str, Any]) -> str:
    blob = json.dumps(base, sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def build_cases(sweep: Sweep) -> list[CaseSpec]:
    """Expand the design and compute derived parameters; raises :class:`SweepError`."""
    points = design_points(sweep)
    base_digest = _base_digest(sweep.base)
    problems: list[tuple[str, str]] = []
    cases: list[CaseSpec] = []
    ids: dict[str, int] = {}
    for i, point in enumerate(points):
        params: dict[str, Any] = dict(point)
        spec = CaseSpec(i, "", params, n_procs=sweep.execution.n_procs)
        ok = True
        for d in sweep.derived.values():
            try:
                params[d.name] = _plain(E.evaluate(d.expr, params))
            except E.ExprError as exc:
                problems.append((d.where, f"{spec.describe()}: {exc}"))
                ok = False
                break
        if not ok:
            continue
        for t, v in sweep.sets:
            _assign(spec, t, v, "[set]", problems)
        owners: list[Axis | Derived] = [*sweep.axes.values(), *sweep.derived.values()]
        for owner in owners:
            if owner.field is not None:
                _assign(spec, owner.field, params[owner.name], owner.where, problems)
        settings = {
            "base": base_digest,
            "scene": [s[:2] for s in spec.scene_sets],
            "foam": [s[:3] for s in spec.foam_sets],
            "n_procs": spec.n_procs,
        }
        spec.case_id = make_case_id(params, list(sweep.axes), settings)
        if spec.case_id in ids:
            problems.append(
                (
                    "design",
                    f"{spec.describe()} and case {ids[spec.case_id]} have the "
                    "same settings (duplicate points)",
                )
            )
            continue
        ids[spec.case_id] = i
        cases.append(spec)
    if problems:
        raise SweepError(sweep.source, _dedupe(problems))
    return cases


def _plain(v: Any) -> Any:
    """Expression results as plain JSON/TOML values (ints stay ints, tuples become lists)."""
    if isinstance(v, list | tuple):
        return [_plain(x) for x in v]
    return v


def _assign(
    spec: CaseSpec, t: Target, value: Any, origin: str, problems: list[tuple[str, str]]
) -> None:
    if t.kind == "scene":
        spec.scene_sets.append((t.text, value, origin))
    elif t.kind == "foam":
        try:
            check_foam_value(value)
        except ValueError as exc:
            problems.append((origin, f"{spec.describe()}: value {value!r}: {exc}"))
            return
        spec.foam_sets.append((t.file, "/".join(t.key), value, origin))
    else:
        try:
            check_n_procs(value)
        except ValueError as exc:
            problems.append((origin, f"{spec.describe()}: {exc}"))
            return
        spec.n_procs = int(value)


def _dedupe(problems: list[tuple[str, str]]) -> list[tuple[str, str]]:
    seen, out = set(), []
    for p in problems:
        if p not in seen:
            seen.add(p)
            out.append(p)
    return out
