"""converge's analysis on made-up runs with known answers (no solver).

A ladder phi(h) = 1 + c h with h halving is exactly first order: Celik's procedure gives p = 1,
the Richardson value 1 and the bands 1.25 c h (Roache's Fs = 1.25 times the distance to it).
"""

from __future__ import annotations

import math

import pytest

from lptfoam.converge.analysis import RunResult, analyse, confirm, next_candidate
from lptfoam.converge.ladders import Design, Ladder, Level

C = 0.08  # phi(h) = 1 + C h
H = [0.25, 0.5, 1.0, 2.0]  # finest first; the base is h = 1


def _design() -> Design:
    lad = Ladder("time_step", "time step [s]", [Level(h, "") for h in H], [2.0, 2.0, 2.0], 2)
    d = Design({"dt": 1.0, "seed": 1}, [lad], ["base", "seed[1]", "seed[2]"])
    d.runs["base"] = {"dt": 1.0, "seed": 1}
    for k, lv in enumerate(lad.levels):
        lv.run = "base" if k == 2 else f"time_step[{k}]"
        if k != 2:
            d.runs[lv.run] = {"dt": lv.value, "seed": 1}
    for k in (1, 2):
        d.runs[f"seed[{k}]"] = {"dt": 1.0, "seed": 1 + k}
    return d


def _runs(d: Design, noise: dict[str, float], failed: tuple[str, ...] = ()) -> dict:
    out = {}
    for name, p in d.runs.items():
        v = 1 + C * p["dt"] + noise.get(name, 0.0)
        ok = name not in failed
        out[name] = RunResult(name, "ok" if ok else "failed", message="" if ok else "crash",
                              times={"cpu_time": 10.0 / p["dt"]}, values={"m": v})  # fmt: skip
    return out


def test_first_order_ladder_bands_and_choice():
    d = _design()
    res = analyse(d, _runs(d, {}), ["m"], 0.05)
    (lad,) = res["metrics"]["m"]["ladders"]
    est = lad["estimate"]
    assert est["kind"] == "monotonic" and est["order"] == pytest.approx(1.0, rel=1e-9)
    assert est["extrapolated"] == pytest.approx(1.0, rel=1e-12)
    assert [r["band"] for r in lad["levels"]] == pytest.approx([1.25 * C * h for h in H])
    # the seeds agree exactly (no noise): the total is the band; tolerance 0.05 * 1.08
    i = next_candidate(res, set())
    chosen = res["candidates"][i]
    # within: 1.25 C h <= 0.054 -> h <= 0.54: the cheapest is h = 0.5 (cost 10/h)
    assert chosen["setting"] == {"time_step": 0.5}
    assert chosen["cost"] == pytest.approx(20.0)


def test_seed_scatter_enters_the_budget_as_a_prediction_band():
    d = _design()
    # s = 0.001: the finest step (C/4 = 0.02) is above the noise t sqrt(2) s = 0.0061
    noise = {"base": 0.0, "seed[1]": 0.001, "seed[2]": -0.001}
    res = analyse(d, _runs(d, noise), ["m"], 0.05)
    s = res["metrics"]["m"]["seeds"]
    assert s["std"] == pytest.approx(0.001) and s["n"] == 3
    # Student-t 97.5 % quantile for 2 dof: 4.302653 (tables); one new run: s sqrt(1 + 1/3)
    assert s["single_run_half_width"] == pytest.approx(4.302653 * 0.001 * math.sqrt(4 / 3), 1e-6)
    base = next(c for c in res["candidates"] if c["is_base"])
    tot = math.hypot(1.25 * C * 1.0, s["single_run_half_width"])
    assert base["errors"]["m"]["total"] == pytest.approx(tot)
    # wider scatter (s = 0.01): the finest step is within the noise, the ladder is "noise"
    # and its band the range of the finest three values, C (1 - 0.25) = 0.06
    res = analyse(d, _runs(d, {"seed[1]": 0.01, "seed[2]": -0.01}), ["m"], 0.05)
    lad = res["metrics"]["m"]["ladders"][0]
    assert lad["estimate"]["kind"] == "noise"
    assert lad["levels"][2]["band"] == pytest.approx(0.06)


def test_failed_level_is_left_out_and_named():
    d = _design()
    res = analyse(d, _runs(d, {}, failed=("time_step[0]",)), ["m"], 0.05)
    assert [f["run"] for f in res["failed"]] == ["time_step[0]"]
    est = res["metrics"]["m"]["ladders"][0]["estimate"]
    assert est["levels_failed"] == [0] and est["order"] == pytest.approx(1.0)
    assert not res["candidates"][0]["within"]  # the failed level is no candidate


def test_divergent_ladder_gives_no_candidate():
    d = _design()
    # differences growing towards the fine level: 1.0, 1.2, 1.3, 1.35 (finest first)
    vals = {"time_step[0]": 1.0, "time_step[1]": 1.2, "base": 1.3, "time_step[3]": 1.35}
    runs = _runs(d, {})
    for n, v in vals.items():
        runs[n].values["m"] = v
    for n in ("seed[1]", "seed[2]"):
        runs[n].values["m"] = 1.3
    res = analyse(d, runs, ["m"], 0.05)
    assert res["metrics"]["m"]["ladders"][0]["estimate"]["kind"] == "divergent"
    assert next_candidate(res, set()) is None


def test_confirmation_adds_the_interaction_and_measured_scatter():
    d = _design()
    res = analyse(d, _runs(d, {}), ["m"], 0.05)
    i = next_candidate(res, set())
    names = d.setting_runs(res["candidates"][i]["levels"], 3, "c")
    assert names[0] == "time_step[1]" and names[1:] == ["c[1]", "c[2]"]
    runs = _runs(d, {"c[1]": 0.05, "c[2]": -0.05})  # these seeds scatter widely
    c = confirm(res, runs, i, names)
    assert not c["confirmed"]
    assert c["metrics"]["m"]["components"]["seeds (measured)"] > 0.054
    runs = _runs(d, {})
    assert confirm(res, runs, i, names)["confirmed"]
