"""Array conventions of the pure-numpy physics: float arrays in, a float back for a scalar."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]
FloatLike = float | Array


def _out(x: Array) -> FloatLike:
    return x[()] if np.ndim(x) == 0 else x


def _a(x: ArrayLike) -> Array:
    return np.asarray(x, dtype=float)


def _dot(a: Array, b: Array) -> Array:
    return np.sum(a * b, axis=-1, keepdims=True)
