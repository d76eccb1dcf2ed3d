"""Initial parcel positions for fill injections (reproducible from a seed)."""

from __future__ import annotations

import math

import numpy as np


def fill_box(
    lo: tuple[float, float, float],
    hi: tuple[float, float, float],
    n: int,
    arrangement: str = "random",
    seed: int = 1,
) -> np.ndarray:
    """``n`` parcel centres in the box ``[lo, hi]``: uniform random, or a centred lattice.

    The lattice has ``ceil(n^(1/3) * edge ratio)`` points per axis and is trimmed to ``n`` points
    chosen at random (seeded) so that the count matches the requested volume fraction exactly.
    """
    lo_a, hi_a = np.asarray(lo, float), np.asarray(hi, float)
    if n <= 0:
        return np.empty((0, 3))
    rng = np.random.default_rng(seed)
    size = hi_a - lo_a
    if arrangement == "random":
        return lo_a + rng.random((n, 3)) * size
    if arrangement != "lattice":
        raise ValueError(f"unknown arrangement {arrangement!r}")
    spacing = (float(np.prod(size)) / n) ** (1 / 3)
    counts = [max(1, math.ceil(s / spacing)) for s in size]
    while math.prod(counts) < n:
        counts = [c + 1 for c in counts]
    axes = [lo_a[i] + (np.arange(counts[i]) + 0.5) * size[i] / counts[i] for i in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    keep = np.sort(rng.choice(len(grid), size=n, replace=False))
    return grid[keep]


def format_positions(points: np.ndarray) -> str:
    """The body of ``constant/kinematicCloudPositions``: a count then ``(x y z)`` lines."""
    if points.size and not np.all(np.isfinite(points)):
        raise ValueError("non-finite parcel position")
    lines = [f"({x:.9g} {y:.9g} {z:.9g})" for x, y, z in points]
    return f"{len(points)}\n(\n" + "\n".join(lines) + "\n)\n"
