"""The spread of a ``normal`` size distribution, as each version's sampler draws it.

A scene's ``normal`` distribution is a normal of standard deviation ``std`` truncated to
[min, max]. Each version's sampling formula is simulated here on its own (10^6 draws), with the
entries lptfoam wrote for that version, and the draws' mean and standard deviation must be those
of the scene's truncated normal (``scipy.stats.truncnorm``):

* v1912 ... v2106, Foundation 9-10 (``normal.C@OpenFOAM-v1912.200626``, ``@version-9``):
  ``a = erf((minValue - expectation)/variance)``, ``b`` likewise with maxValue, ``x =
  erfInv(u (b - a) + a) variance + expectation``, u uniform in [0, 1), with its own
  approximation of erfInv (Winitzki's, ``a_ = 0.147``) -- a standard deviation of
  variance/sqrt(2), so lptfoam must write variance = sqrt(2) std;
* v2112 on (``normal.C@OpenFOAM-v2112``) and Foundation 11+ (``src/OpenFOAM/distributions/
  normal/normal.C@version-11``, ``sampleForZeroQ``): ``p = Phi(a) + u (Phi(b) - Phi(a))`` with
  ``Phi`` the normal CDF of ``(x - mu)/sigma``, ``x = mu + sigma sqrt(2) erfInv(2p - 1)``.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import special, stats
from static_conformance import cloud_file, parse

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "models"))
from conformance_scenes import plan_for, scene_with  # noqa: E402

from lptfoam.case.context import build_context  # noqa: E402
from lptfoam.case.writer import render_files  # noqa: E402
from lptfoam.foam.versions import parse_version  # noqa: E402

MEAN, STD, LO, HI = 1.0e-4, 2.0e-5, 5.0e-5, 1.5e-4
N = 1_000_000


def _written(version: str) -> dict:
    """The sizeDistribution entries lptfoam writes for ``version`` (its sub-dictionary merged)."""
    dist = {"type": "normal", "mean": MEAN, "std": STD, "min": LO, "max": HI}
    scene = scene_with({"particles": {"diameter": None, "size_distribution": dist}}, "MPPICFoam")
    v = parse_version(version)
    files = render_files(build_context(scene, plan_for(scene), version=v))
    cloud = parse(files[f"constant/{cloud_file(v)}"])
    sd = dict(next(iter(cloud["subModels"]["injectionModels"].values()))["sizeDistribution"])
    return {**sd, **sd.get("normalDistribution", {})}


def _old_erf_inv(y: np.ndarray, a: float = 0.147) -> np.ndarray:
    """``normal::erfInv`` of v1912 (normal.C@OpenFOAM-v1912.200626, lines 131-141)."""
    k = 2.0 / (math.pi * a) + 0.5 * np.log(1.0 - y * y)
    h = np.log(1.0 - y * y) / a
    return np.sign(y) * np.sqrt(-k + np.sqrt(k * k - h))


def _old_sampler(sd: dict, u: np.ndarray) -> np.ndarray:
    mu, var = float(sd["expectation"]), float(sd["variance"])
    lo, hi = float(sd["minValue"]), float(sd["maxValue"])
    a, b = special.erf((lo - mu) / var), special.erf((hi - mu) / var)
    return np.clip(_old_erf_inv(u * (b - a) + a) * var + mu, lo, hi)


def _new_sampler(sd: dict, u: np.ndarray) -> np.ndarray:
    mu, sigma = float(sd["mu"]), float(sd["sigma"])
    lo = float(sd.get("minValue", sd.get("min")))
    hi = float(sd.get("maxValue", sd.get("max")))
    phi_a = 0.5 * (1 + special.erf((lo - mu) / sigma / math.sqrt(2)))
    phi_b = 0.5 * (1 + special.erf((hi - mu) / sigma / math.sqrt(2)))
    p = u * (phi_b - phi_a) + phi_a
    return np.clip(mu + sigma * math.sqrt(2) * special.erfinv(2 * p - 1), lo, hi)


@pytest.mark.parametrize(("version", "sampler"), [
    ("v1912", _old_sampler), ("v2106", _old_sampler), ("9", _old_sampler), ("10", _old_sampler),
    ("v2112", _new_sampler), ("v2412", _new_sampler), ("11", _new_sampler), ("12", _new_sampler),
])  # fmt: skip
def test_the_sampled_spread_is_the_scenes(version, sampler):
    want = stats.truncnorm((LO - MEAN) / STD, (HI - MEAN) / STD, loc=MEAN, scale=STD)
    draws = sampler(_written(version), np.random.default_rng(17).random(N))
    assert draws.mean() == pytest.approx(want.mean(), rel=2e-3)
    assert draws.std() == pytest.approx(want.std(), rel=5e-3), (
        f"{version}: std {draws.std():.4g}, the scene's truncated normal {want.std():.4g}"
    )
