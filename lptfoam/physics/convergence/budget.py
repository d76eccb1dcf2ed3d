"""The total error of one setting of a result.

Total error of one setting: the root sum of squares of its independent bands (every ladder's
band at that setting and the seed half-width), as Stern, Wilson, Coleman & Paterson (2001,
J. Fluids Eng. 123:793) combine the iterative, grid, time-step and other parameter
uncertainties, U^2 = sum U_i^2, and ASME V&V 20-2009 combines numerical, input and data
uncertainties. A band that is unknown makes the total unknown: never a silent zero.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

__all__ = ["ErrorBudget", "error_budget"]


@dataclass(frozen=True)
class ErrorBudget:
    """The bands of one setting of one metric and their total (root sum of squares)."""

    components: Mapping[str, float | None]
    total: float | None
    rule: str
    note: str = ""
    unknown: tuple[str, ...] = field(default=())


_RULE = (
    "root sum of squares of independent bands, U^2 = sum U_i^2 "
    "(Stern et al. 2001, J. Fluids Eng. 123:793; ASME V&V 20-2009)"
)


def error_budget(components: Mapping[str, float | None]) -> ErrorBudget:
    """Combine named absolute bands (each ladder's band at this setting, the seed half-width).

    A component given as ``None`` (no defensible band) makes the total ``None`` and is named
    in the note. Non-finite or negative bands are refused with ``ValueError``.
    """
    for name, v in components.items():
        if v is not None and not (math.isfinite(v) and v >= 0.0):
            raise ValueError(f"band {name!r} must be a finite number >= 0, got {v}")
    unknown = tuple(k for k, v in components.items() if v is None)
    if not components:
        return ErrorBudget({}, None, _RULE, "No band to combine.", ())
    if unknown:
        return ErrorBudget(
            dict(components), None, _RULE,
            f"No defensible band for {', '.join(unknown)}: the total error is unknown.", unknown,
        )  # fmt: skip
    total = math.sqrt(math.fsum(v * v for v in components.values() if v is not None))
    return ErrorBudget(dict(components), total, _RULE)
