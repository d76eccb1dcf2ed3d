"""Time directories and processor directories of an OpenFOAM case."""

from __future__ import annotations

import math
import re
from pathlib import Path

__all__ = [
    "list_times",
    "latest_time",
    "time_dir",
    "list_processor_dirs",
    "is_decomposed",
    "list_processor_times",
]

_PROC_RE = re.compile(r"^processor(\d+)$")


def _time_value(name: str) -> float | None:
    try:
        v = float(name)
    except ValueError:
        return None
    if not math.isfinite(v):  # "inf", "nan" are not time directories
        return None
    return v


def list_times(case_dir: str | Path) -> list[tuple[float, str]]:
    """Numeric time directories of ``case_dir`` as ``(value, name)``, sorted by value.

    Directories whose name is not a finite number (``constant``, ``system``, ``processor0``,
    ``VTK`` ...) are ignored; ``0`` is included.  Equal values written differently (``0.1`` and
    ``0.10``) are both listed, ordered by name.
    """
    case = Path(case_dir)
    out = []
    if not case.is_dir():
        raise FileNotFoundError(f"case directory not found: {case}")
    for p in case.iterdir():
        if not p.is_dir():
            continue
        v = _time_value(p.name)
        if v is not None:
            out.append((v, p.name))
    out.sort()
    return out


def latest_time(case_dir: str | Path, processor: bool | None = None) -> tuple[float, str] | None:
    """Largest time ``(value, name)`` or None when there is none.

    ``processor=None`` looks at the case's own time directories and, if there are none besides
    ``0`` but the case is decomposed, at the processor directories' common times.
    ``processor=True`` uses only the processor times, ``False`` only the case's.
    """
    if processor:
        times = list_processor_times(case_dir)
    else:
        times = list_times(case_dir)
        if processor is None and is_decomposed(case_dir):
            ptimes = list_processor_times(case_dir)
            if ptimes and (not times or ptimes[-1][0] > times[-1][0]):
                times = ptimes
    return times[-1] if times else None


def time_dir(case_dir: str | Path, time: float | str) -> Path:
    """Directory of ``time`` (a name, or a value matched numerically) in ``case_dir``."""
    case = Path(case_dir)
    if isinstance(time, str) and (case / time).is_dir():
        return case / time
    want = float(time)
    for v, name in list_times(case):
        if v == want or math.isclose(v, want, rel_tol=1e-12, abs_tol=1e-300):
            return case / name
    raise FileNotFoundError(f"no time directory {time!r} in {case}")


def list_processor_dirs(case_dir: str | Path) -> list[Path]:
    """``processor0``, ``processor1``, ... sorted by number (not alphabetically).

    Raises NotImplementedError for collated decompositions (``processors<N>``), which this
    reader does not support.
    """
    case = Path(case_dir)
    if not case.is_dir():
        return []
    procs = []
    collated = False
    for p in case.iterdir():
        if not p.is_dir():
            continue
        m = _PROC_RE.match(p.name)
        if m:
            procs.append((int(m.group(1)), p))
        elif re.match(r"^processors\d+", p.name):
            collated = True
    if collated and not procs:
        raise NotImplementedError(
            f"{case}: collated decomposition (processors<N>/) is not supported; "
            "use fileHandler uncollated"
        )
    procs.sort()
    return [p for _, p in procs]


def is_decomposed(case_dir: str | Path) -> bool:
    """True if ``case_dir`` has ``processor<N>`` directories."""
    return bool(list_processor_dirs(case_dir))


def list_processor_times(case_dir: str | Path) -> list[tuple[float, str]]:
    """Times present in *every* ``processor<N>`` directory, sorted; [] if not decomposed."""
    procs = list_processor_dirs(case_dir)
    if not procs:
        return []
    common: dict[str, float] | None = None
    for p in procs:
        names = {name: v for v, name in list_times(p)}
        common = names if common is None else {k: v for k, v in common.items() if k in names}
    return sorted((v, k) for k, v in (common or {}).items())
