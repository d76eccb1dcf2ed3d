"""The SQLite results store: WAL, merge rules, and two processes writing one store at once."""

from __future__ import annotations

import multiprocessing as mp
import sqlite3

import pytest

from lptfoam.sweep.analysis import analyse, select_reference_case
from lptfoam.sweep.cases import CaseSpec
from lptfoam.sweep.store import Store
from lptfoam.sweep.table import write_csv


def _rec(cid, status, started, updated, **kw):
    return {"case_id": cid, "index": 0, "params": {"a": 1}, "status": status,
            "started": started, "updated": updated, **kw}  # fmt: skip


def test_wal_and_merge_rules(tmp_path):
    with Store(tmp_path / "r.sqlite") as s:
        assert s.conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
        s.sync_cases([CaseSpec(0, "c0", {"a": 1}), CaseSpec(1, "c1", {"a": 2})],
                     lambda c: tmp_path / c)  # fmt: skip
        assert s.counts()["pending"] == 2
        assert s.apply(_rec("c0", "running", 10.0, 11.0))
        assert s.apply(_rec("c0", "ok", 10.0, 12.0, metrics={"m": 1.5}, wall_time=2.0))
        assert not s.apply(_rec("c0", "running", 10.0, 11.0))  # older record of that attempt
        assert not s.apply(_rec("c0", "ok", 10.0, 12.0, metrics={"m": 1.5}))  # same again...
        row = s.row("c0")
        assert row["status"] == "ok" and row["metrics"] == {"m": 1.5} and row["attempts"] == 1
        # a second attempt (later start) replaces it and counts once more
        assert s.apply(_rec("c0", "failed", 20.0, 21.0, kind="divergence"))
        assert s.row("c0")["attempts"] == 2 and s.row("c0")["kind"] == "divergence"
        assert not s.apply(_rec("c0", "ok", 10.0, 99.0))  # the first attempt can never return
        # interrupted records make the case pending again (a rerun picks it up)
        s.apply(_rec("c1", "interrupted", 5.0, 6.0))
        assert s.row("c1")["status"] == "pending"
        # retiring: a case no longer in the design keeps its row but leaves the counts
        s.sync_cases([CaseSpec(0, "c1", {"a": 2})], lambda c: tmp_path / c)
        assert [r["case_id"] for r in s.rows()] == ["c1"]
        assert len(s.rows(all_cases=True)) == 2
        with pytest.raises(ValueError):
            s.apply(_rec("c1", "bogus", 7.0, 8.0))
        # the CHECK constraint guards the column
        with pytest.raises(sqlite3.IntegrityError), s.tx() as c:
            c.execute("UPDATE cases SET status = 'weird'")
        assert s.integrity() == "ok"


def _writer(path: str, me: int, n_rows: int, rounds: int) -> None:
    s = Store(path, timeout=30)
    for k in range(rounds):
        for i in range(n_rows):
            # both processes write every row: attempts interleave, each update is one record
            t = 1000.0 + k * 10 + me
            s.apply(_rec(f"c{i}", "running", t, t + 0.5))
            s.set_progress(f"c{i}", t, 0.5)
            s.apply(_rec(f"c{i}", "ok", t, t + 1.0, metrics={"who": me, "k": k}))
        s.set_meta(f"writer{me}", str(k))
    s.close()


def test_two_processes_writing_one_store_never_corrupt_it(tmp_path):
    path = str(tmp_path / "r.sqlite")
    n_rows, rounds = 20, 15
    with Store(path) as s:
        s.sync_cases([CaseSpec(i, f"c{i}", {"i": i}) for i in range(n_rows)], lambda c: c)
    ctx = mp.get_context("spawn")
    procs = [ctx.Process(target=_writer, args=(path, me, n_rows, rounds)) for me in (0, 1)]
    for p in procs:
        p.start()
    for p in procs:
        p.join(120)
        assert p.exitcode == 0
    with Store(path) as s:
        assert s.integrity() == "ok"
        rows = s.rows()
        assert len(rows) == n_rows and {r["status"] for r in rows} == {"ok"}
        # the newest attempt won everywhere: round rounds-1 of writer 1 (latest start)
        assert all(r["metrics"] == {"who": 1, "k": rounds - 1} for r in rows)
        assert all(rounds <= r["attempts"] <= 2 * rounds for r in rows)  # stale ones refused
        assert s.get_meta("writer0") == s.get_meta("writer1") == str(rounds - 1)


def _rows():
    def row(i, dt, scheme, err_v, cost):
        return {"idx": i, "case_id": f"c{i}", "status": "ok", "kind": "success",
                "params": {"dt": dt, "scheme": scheme}, "metrics": {"v": err_v},
                "wall_time": cost, "cpu_time": cost, "n_procs": 1}  # fmt: skip

    rows = [row(0, 1e-4, "a", 1.000, 10.0), row(1, 1e-3, "a", 1.004, 2.0),
            row(2, 1e-2, "a", 1.050, 0.5), row(3, 1e-3, "b", 1.020, 1.5),
            row(4, 1e-2, "b", 1.200, 0.4), row(5, 1e-3, "c", 1.001, 5.0)]  # fmt: skip
    rows.append({**row(6, 1e-1, "a", 0.0, 0.1), "status": "failed", "metrics": None})
    return rows


def test_pareto_front_and_cheapest_within_tolerance():
    spec = {"name": "s", "axes": {"dt": {}, "scheme": {}}, "metrics": {"v": {}},
            "reference": {"metric": "v", "case": {"dt": "min"}, "tolerance": 0.01,
                          "cost": "wall_time", "error": "relative"}}  # fmt: skip
    a = analyse(spec, _rows())
    assert a["reference_case"] == "c0"
    errors = {r["case_id"]: r["error"] for r in a["rows"]}
    assert errors["c1"] == pytest.approx(0.004) and errors["c6"] is None
    # front by cost: c4 (0.4, 0.2), c2 (0.5, 0.05), c3 (1.5, 0.02), c1 (2, 0.004), c5 (5, 0.001),
    # c0 (10, 0)
    assert [r["case_id"] for r in a["front"]] == ["c4", "c2", "c3", "c1", "c5", "c0"]
    assert a["cheapest"]["case_id"] == "c1"
    assert analyse(spec, _rows(), tolerance=0.03)["cheapest"]["case_id"] == "c3"
    none = analyse(spec, _rows(), tolerance=1e-6)
    assert none["cheapest"] is None and "no case besides the reference" in none["notes"][0]
    # an analytic value and a formula of the parameters give the same errors
    spec["reference"] = {**spec["reference"], "case": None, "value": 1.0}
    assert analyse(spec, _rows())["cheapest"]["case_id"] == "c1"
    spec["reference"] = {**spec["reference"], "value": None, "expr": "1.0 + 0 * dt"}
    assert analyse(spec, _rows())["cheapest"]["case_id"] == "c1"
    with pytest.raises(ValueError, match="selects 3 case"):
        select_reference_case(_rows(), {"dt": 1e-3})


def test_csv_export_has_params_metrics_and_errors(tmp_path):
    import csv

    spec = {"name": "s", "axes": {"dt": {}, "scheme": {}}, "metrics": {"v": {}},
            "reference": {"metric": "v", "value": 1.0, "cost": "cpu_time"}}  # fmt: skip
    a = analyse(spec, _rows())
    write_csv(spec, a["rows"], tmp_path / "r.csv")
    with open(tmp_path / "r.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 7
    assert {"dt", "scheme", "v", "error", "cost", "status", "case_id"} <= set(rows[0])
    assert rows[6]["status"] == "failed" and rows[6]["error"] == ""
    assert float(rows[1]["error"]) == pytest.approx(0.004)


def test_case_line_and_report_show_a_doubted_kind():
    """An under-resolved run is kept as a result (status ok) but its kind stays visible."""
    from lptfoam.sweep.report import _kind_note
    from lptfoam.sweep.view import case_line

    msg = "each time step is 38.9 particle response times"
    row = {"case_id": "c1", "params": {"dt": 0.03}, "status": "ok", "wall_time": 1.0,
           "kind": "under_resolved", "message": msg}  # fmt: skip
    assert "ok (under_resolved: each time step is 38.9" in case_line(row, 1, 2)
    assert _kind_note(row) == " (under_resolved)"
    clean = {**row, "kind": "success", "message": "finished"}
    assert case_line(clean, 1, 2).endswith("): ok in 1.0 s") and _kind_note(clean) == ""
    failed = {**row, "status": "failed", "kind": "divergence", "message": "Courant 1e9"}
    assert "FAILED (divergence: Courant 1e9)" in case_line(failed, 2, 2)
