"""The scatter of a result over runs that differ only in their seeds.

Stochastic (runs of one setting with different seeds): mean, sample standard deviation,
standard error s/sqrt(n) and the Student-t interval mean +- t_{(1+c)/2, n-1} s/sqrt(n). The t
quantile is computed here (no scipy at run time) by inverting the t distribution's CDF,
P(T > |t|) = I_x(df/2, 1/2)/2 at x = df/(df + t^2), with the regularised incomplete beta
function I_x from its continued fraction (DLMF 8.17.22) and symmetry (DLMF 8.17.4).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = [
    "SeedStatistics",
    "above_seed_noise",
    "regularized_incomplete_beta",
    "seed_statistics",
    "student_t_cdf",
    "student_t_quantile",
]


def _log_beta(a: float, b: float) -> float:
    return math.lgamma(a) + math.lgamma(b) - math.lgamma(a + b)


def _beta_continued_fraction(x: float, a: float, b: float) -> float:
    """The continued fraction of I_x(a, b) (DLMF 8.17.22), modified Lentz evaluation."""
    tiny = 1e-300
    f = c = 1.0
    d = 0.0
    for m in range(1, 10_000):
        k = m // 2
        if m % 2:  # d_{2k+1}
            num = -(a + k) * (a + b + k) * x / ((a + 2 * k) * (a + 2 * k + 1))
        else:  # d_{2k}
            num = k * (b - k) * x / ((a + 2 * k - 1) * (a + 2 * k))
        d = 1.0 + num * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + num / c
        c = c if abs(c) > tiny else tiny
        f *= c * d
        if abs(c * d - 1.0) < 1e-16:
            break
    return f


def regularized_incomplete_beta(x: float, a: float, b: float) -> float:
    """I_x(a, b) for 0 <= x <= 1, a, b > 0 (continued fraction, DLMF 8.17.22 and 8.17.4)."""
    if not (a > 0.0 and b > 0.0):
        raise ValueError(f"a and b must be positive, got a = {a}, b = {b}")
    if not 0.0 <= x <= 1.0:
        raise ValueError(f"x must lie in [0, 1], got {x}")
    if x in (0.0, 1.0):
        return x
    if x > (a + 1.0) / (a + b + 2.0):  # the fraction converges fast only below this point
        return 1.0 - regularized_incomplete_beta(1.0 - x, b, a)
    front = math.exp(a * math.log(x) + b * math.log1p(-x) - _log_beta(a, b)) / a
    return front / _beta_continued_fraction(x, a, b)


def student_t_cdf(t: float, df: float) -> float:
    """P(T <= t) for Student's t with ``df`` degrees of freedom, through I_x."""
    if not df > 0.0:
        raise ValueError(f"degrees of freedom must be positive, got {df}")
    tail = 0.5 * regularized_incomplete_beta(df / (df + t * t), 0.5 * df, 0.5)
    return 1.0 - tail if t > 0.0 else tail


def _student_t_pdf(t: float, df: float) -> float:
    log_c = math.lgamma(0.5 * (df + 1.0)) - math.lgamma(0.5 * df) - 0.5 * math.log(df * math.pi)
    return math.exp(log_c - 0.5 * (df + 1.0) * math.log1p(t * t / df))


def student_t_quantile(q: float, df: float) -> float:
    """The t with P(T <= t) = q (0 < q < 1): Newton steps on the CDF inside a bisection bracket."""
    if not 0.0 < q < 1.0:
        raise ValueError(f"the probability must lie in (0, 1), got {q}")
    if q < 0.5:
        return -student_t_quantile(1.0 - q, df)
    if q == 0.5:
        return 0.0
    lo, hi = 0.0, 1.0
    while student_t_cdf(hi, df) < q:
        lo, hi = hi, 2.0 * hi
    t = 0.5 * (lo + hi)
    for _ in range(200):
        f = student_t_cdf(t, df) - q
        if f == 0.0:
            return t
        lo, hi = (t, hi) if f < 0.0 else (lo, t)
        step = t - f / _student_t_pdf(t, df)
        new = step if lo < step < hi else 0.5 * (lo + hi)  # a Newton step out of the bracket
        if abs(new - t) <= 4e-16 * t:  # bisects instead
            return new
        t = new
    return t


@dataclass(frozen=True)
class SeedStatistics:
    """Scatter of one metric over runs that differ only in their seeds.

    ``half_width`` is the Student-t half-width of the ``confidence`` interval of the mean,
    ``t s / sqrt(n)``; ``std`` the scatter of a single run. ``None`` where fewer than two
    finite values exist.
    """

    n: int
    mean: float | None
    std: float | None
    standard_error: float | None
    half_width: float | None
    confidence: float
    note: str
    n_failed: int = 0

    @property
    def interval(self) -> tuple[float, float] | None:
        if self.mean is None or self.half_width is None:
            return None
        return self.mean - self.half_width, self.mean + self.half_width


def seed_statistics(values: Sequence[float | None], confidence: float = 0.95) -> SeedStatistics:
    """Mean, standard error and Student-t interval of ``values`` (failed seeds as None/NaN)."""
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"the confidence must lie in (0, 1), got {confidence}")
    xs = [float(v) for v in values if v is not None and math.isfinite(v)]
    n_failed = len(values) - len(xs)
    failed = (
        f" {n_failed} seed(s) failed or gave no finite value and were left out." if n_failed else ""
    )
    n = len(xs)
    if n == 0:
        return SeedStatistics(0, None, None, None, None, confidence, "No usable seed." + failed,
                              n_failed)  # fmt: skip
    mean = math.fsum(xs) / n
    if n == 1:
        return SeedStatistics(1, mean, None, None, None, confidence,
                              "One usable seed: no scatter can be estimated." + failed,
                              n_failed)  # fmt: skip
    std = math.sqrt(math.fsum((x - mean) ** 2 for x in xs) / (n - 1))
    se = std / math.sqrt(n)
    t = student_t_quantile(0.5 * (1.0 + confidence), n - 1)
    note = (
        "All seeds gave the same value: this metric shows no scatter over the seeds varied."
        if std == 0.0
        else f"{n} seeds; Student-t {100 * confidence:g} % interval (t = {t:.4g}, {n - 1} dof)."
    )
    return SeedStatistics(n, mean, std, se, t * se, confidence, note + failed, n_failed)


def above_seed_noise(difference: float, seeds: SeedStatistics) -> bool | None:
    """Is a difference between two single runs larger than their seed scatter explains?

    The difference of two independent runs scatters with sqrt(2) s; it is significant at the
    seeds' confidence level if |difference| > t sqrt(2) s. ``None`` without a scatter estimate.
    A ladder whose finest step is not above the noise has an observed order made of noise.
    """
    if seeds.std is None or seeds.half_width is None or seeds.standard_error is None:
        return None
    if seeds.std == 0.0:
        return bool(difference != 0.0)
    t = seeds.half_width / seeds.standard_error
    return bool(abs(float(difference)) > t * math.sqrt(2.0) * seeds.std)
