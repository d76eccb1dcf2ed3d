"""Log parser on synthetic snippets (formats copied from real v1912 logs)."""

from __future__ import annotations

import json
import math
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from synthlog import FATAL_IO, FATAL_PLAIN, FPE_STACK, header, prefixed, run, step

from lptfoam.run.logparse import (
    LogParser,
    LogSummary,
    parse_log,
    read_series_json,
    to_columns,
    write_series_json,
)


def test_header_facts():
    s = parse_log(run([0.1]))
    assert s.version == "1912" and s.build == "OPENFOAM=1912 patch=200626"
    assert s.solver == "MPPICFoam" and s.exec_line == "MPPICFoam" and s.n_procs == 1
    assert s.trap_fpe is True and s.header["Host"] == "vm" and s.header["Time"] == "05:28:47"
    s = parse_log(header(exec_="DPMFoam -parallel", trap=False).replace("nProcs : 1", "nProcs : 2"))
    assert s.solver == "DPMFoam" and s.n_procs == 2 and s.trap_fpe is False and s.n_steps == 0


def test_courant_belongs_to_the_following_time_line():
    text = run([0.1, 0.2, 0.3], [0.5, 0.7, 0.9])
    p = LogParser()
    got = []
    for ln in text.splitlines(keepends=True):
        rec = p.feed(ln)
        if rec is not None:
            got.append(rec)
            # when a step completes, the next step's Courant line has not been read yet
            assert p.current is None
        if ln.startswith("Courant Number mean:") and got:
            # printed before its Time line: visible live, but not attached to the last record
            assert p.courant_max == float(ln.split()[-1])
            assert got[-1].courant_max != p.courant_max
    assert [(r.time, r.courant_max) for r in got] == [(0.1, 0.5), (0.2, 0.7), (0.3, 0.9)]
    assert got[1].courant_mean == pytest.approx(0.7 / 3)
    assert p.finish().n_steps == 3


def test_step_fields():
    text = header() + step(
        0.02, 0.3, n=2873, mass=0.076947165, added=2873, injected=2873, alpha=(0.23, 0.367),
        subcycles=7, delta_t=2e-4, escape=(3, 0.001), stick=(2, 0.0005), exec_time=1.19,
    )  # fmt: skip
    r = parse_log(text).records[0]
    assert (r.index, r.time, r.delta_t) == (1, 0.02, 2e-4)
    assert (r.courant_mean, r.courant_max) == (pytest.approx(0.1), 0.3)
    assert (r.n_parcels, r.mass_in_system, r.parcels_added) == (2873, 0.076947165, 2873)
    assert (r.linear_momentum, r.kinetic_energy, r.particles_per_parcel) == (0.0123, 0.00123, 750)
    assert (r.parcels_injected_total, r.mass_injected_total) == (2873, pytest.approx(0.077947165))
    assert (r.alpha_min, r.alpha_max, r.min_dense_parcels, r.subcycles) == (0.23, 0.367, 88, 7)
    assert (r.execution_time, r.clock_time, r.continuity_sum_local) == (1.19, 1.0, 1.7e-08)
    outlet = {"escape": (3, 0.001), "stick": (2, 0.0005)}
    assert r.fates == {"system": {"escape": (0, 0.0)}, "outlet": outlet}
    assert r.escaped_number == 3 and r.escaped_mass == 0.001 and r.stuck_mass == 0.0005
    assert r.complete and not r.has_nan


def test_delta_t_from_time_difference_when_not_printed():
    s = parse_log(run([0.0002, 0.0004, 0.0006]))
    assert [r.delta_t for r in s.records] == [None, 0.0002, 0.0002]


def test_system_escape_double_count_not_added():
    # non-wall escape patches are also counted in "Parcel fate: system" (injectionChannel)
    r = parse_log(header() + step(0.1, escape=(5, 0.2), system_escape=(5, 0.2))).records[0]
    assert r.escaped_number == 5 and r.escaped_mass == 0.2


def test_nan_in_residuals_and_vectors():
    text = run([0.1]) + step(0.2, residual="nan", momentum="nan") + "End\n"
    s = parse_log(text)
    assert s.has_nan and s.nan_count == 3  # residual, (0 0 -nan), |Linear momentum| = nan
    assert "(0 0 -nan)" in s.first_nan_line and s.first_nan_time == 0.2  # cloud block first
    assert [r.has_nan for r in s.records] == [False, True]
    assert math.isnan(s.records[1].linear_momentum)
    s = parse_log(run([0.1]).replace("(0 0 -0.0123)", "(-nan -nan -nan)"))
    assert s.has_nan and s.records[0].has_nan and s.records[0].linear_momentum == 0.0123
    s = parse_log(run([0.1]).replace("Final residual = 1e-08", "Final residual = inf"))
    assert s.has_nan


def test_words_containing_nan_or_inf_are_not_numbers():
    text = run([0.1]).replace("Selecting patch interaction", "Selecting inflow info nanoparticle")
    text = text.replace("Case   : /tmp/case", "Case   : /tmp/nan0/inf")
    text = text.replace("Evolving kinematicCloud", "Evolving kinematicCloud (infinite nano)")
    assert not parse_log(text).has_nan


def test_courant_nan_is_flagged():
    s = parse_log(run([0.1, 0.2], [0.1, float("nan")]))
    assert s.has_nan and math.isnan(s.records[1].courant_max) and s.courant_max == 0.1


def test_no_courant_lines_icouncoupled():
    s = parse_log(run([5e-5, 1e-4], [None, None], exec_="icoUncoupledKinematicParcelFoam"))
    assert s.n_steps == 2 and s.courant_max is None and s.courant_series == []
    assert [r.courant_max for r in s.records] == [None, None]


def test_end_and_finalising():
    s = parse_log(run([0.1]) + "Finalising parallel run\n")
    assert s.ended and s.finalised_parallel and s.last_phase == "end"
    s = parse_log(run([0.1], end=False))
    assert not s.ended and not s.finalised_parallel


def test_step_cut_off_by_crash_is_kept_incomplete():
    text = run([0.1], end=False) + step(0.2, 4e26, exec_time=None).split("Cloud: kine")[0]
    s = parse_log(text + FPE_STACK)
    assert s.n_steps == 2 and s.records[1].time == 0.2 and not s.records[1].complete
    assert s.records[1].courant_max == 4e26 and s.courant_max == 4e26
    assert s.floating_point_exception and s.signal == "SIGFPE" and s.stack_trace
    assert s.stack_frames[:4] == [
        "Foam::error::printStack",
        "Foam::sigFpe::sigHandler",
        "?",
        "Foam::symGaussSeidelSmoother::smooth",
    ]


def test_courant_printed_but_time_line_never_came():
    s = parse_log(run([0.1], end=False) + "Courant Number mean: 1e+83 max: 2.4e+85\n" + FPE_STACK)
    assert s.n_steps == 1 and s.trailing_courant_max == 2.4e85 and s.courant_max == 2.4e85


def test_fatal_io_error_block():
    s = parse_log(run([0.1], end=False) + FATAL_IO)
    f = s.fatal
    assert f is not None and f.io and s.fatal_count == 1
    assert f.message == (
        "Unknown patchInteractionModel type bogusInteraction\n\nValid patchInteractionModel types"
        " :\n5(localInteraction multiInteraction none rebound standardWallInteraction)"
    )
    assert (f.file, f.scope) == ("/nonexistent/case/constant/kinematicCloudProperties", "subModels")
    assert (f.line_start, f.line_end) == (60, 181)
    assert f.function.startswith("static Foam::autoPtr<Foam::PatchInteractionModel")
    assert f.source == "lnInclude/PatchInteractionModelNew.C at line 49"
    loc = "/nonexistent/case/constant/kinematicCloudProperties (subModels) lines 60-181"
    assert f.location == loc
    assert f.text.startswith("FOAM FATAL IO ERROR: Unknown patchInteractionModel")
    assert s.exit_message == "FOAM aborting" and s.stack_trace and not s.floating_point_exception
    assert s.stack_frames == ["Foam::error::printStack", "Foam::IOerror::abort", "?"]


def test_fatal_plain_and_at_line_location():
    s = parse_log(header() + FATAL_PLAIN)
    assert not s.fatal.io and s.fatal.message == 'cannot find file "/nonexistent/case/constant/g"'
    assert s.fatal.file is None and s.exit_message == "FOAM exiting"
    txt = FATAL_IO.replace("from line 60 to line 181.", "at line 12.")
    s = parse_log(header() + txt)
    assert (s.fatal.line_start, s.fatal.line_end) == (12, 12)
    # message on the header line itself
    s = parse_log("--> FOAM FATAL ERROR : Could not find mandatory etc entry 'controlDict'\n")
    assert s.fatal.message == "Could not find mandatory etc entry 'controlDict'"


def test_fatal_from_separate_stderr():
    s = parse_log(run([0.1], end=False), stderr=FATAL_IO)
    assert s.fatal is not None and s.n_steps == 1 and s.stack_trace


def test_warnings_deduplicated_and_counted():
    w = (
        "--> FOAM Warning : \n"
        "    From function Foam::IOstreamOption::formatEnum(const Foam::word&)\n"
        "    in file db/IOstreams/IOstreams/IOstreamOption.C at line 64\n"
        "    Unknown format specifier 'bogus', using 'ascii'\n"
    )
    w2 = "--> FOAM Warning : PWD is not the cwd() - reverting to physical description\n"
    s = parse_log(header() + w + "Create mesh\n" + w + w2 + run([0.1])[len(header()) :] + w)
    assert [(x.message, x.count) for x in s.warnings] == [
        ("Unknown format specifier 'bogus', using 'ascii'", 3),
        ("PWD is not the cwd() - reverting to physical description", 1),
    ]
    assert s.warnings[0].function == "Foam::IOstreamOption::formatEnum(const Foam::word&)"
    assert s.warning_count == 4 and s.n_steps == 1  # the step after a warning still parses


def test_parallel_prefixes_no_double_counting():
    w = "--> FOAM Warning : \n    From function f()\n    in file x.C at line 1\n    careful\n"
    text = header(nprocs=2) + prefixed(w, 0) + prefixed(w, 1)
    text += run([0.1, 0.2])[len(header()) :].replace("End\n", "")
    # a rank-1 copy of step output (Pout) must not create records or change counts
    text += prefixed("Time = 0.3\n    Current number of parcels       = 7\n", 1)
    text += prefixed(FATAL_IO, 0) + prefixed(FATAL_IO, 1)
    text += "FOAM parallel run aborting\n"
    text += "MPI_ABORT was invoked on rank 0 in communicator MPI_COMM_WORLD with errorcode 1.\n"
    s = parse_log(text)
    assert s.n_procs == 2 and s.n_steps == 2 and [r.n_parcels for r in s.records] == [100, 100]
    assert [(x.message, x.count) for x in s.warnings] == [("careful", 1)]
    assert s.fatal is not None and s.fatal.rank == 0 and s.fatal_count == 1
    assert s.fatal.message.startswith("Unknown patchInteractionModel type bogusInteraction")
    assert s.fatal.line_start == 60 and s.mpi_abort and s.stack_trace


def test_parallel_warning_on_one_rank_only_is_counted():
    w = "--> FOAM Warning : \n    From function g()\n    in file y.C at line 2\n    only one\n"
    s = parse_log(header(nprocs=2) + prefixed(w, 1) + prefixed(w, 1))
    assert [(x.message, x.count) for x in s.warnings] == [("only one", 2)]


def test_mpi_signal_lines():
    text = run([0.1], end=False) + (
        "[vm:05933] *** Process received signal ***\n"
        "[vm:05933] Signal: Floating point exception (8)\n"
        "[vm:05933] Signal code:  (-6)\n"
        "mpirun noticed that process rank 0 with PID 0 on node vm exited on signal 8"
        " (Floating point exception).\n"
    )
    s = parse_log(text)
    assert s.floating_point_exception and s.signal == "SIGFPE"
    s = parse_log(run([0.1], end=False) + "mpirun noticed that process rank 1 with PID 0 on node"
                  " vm exited on signal 9 (Killed).\n")  # fmt: skip
    assert s.signal == "SIGKILL" and not s.floating_point_exception


def test_header_trapfpe_text_is_not_an_fpe():
    s = parse_log(run([0.1]))
    assert "Floating point exception trapping enabled" in s.header["trapFpe"]
    assert not s.floating_point_exception and s.signal is None


def test_feed_multiline_and_crlf():
    text = run([0.1, 0.2])
    p = LogParser()
    rec = p.feed(text.replace("\n", "\r\n"))  # a chunk with embedded newlines
    assert rec is not None and rec.time == 0.2
    assert p.finish().n_steps == 2 and p.ended


def test_parse_log_sources(tmp_path):
    text = run([0.1, 0.2])
    f = tmp_path / "log.MPPICFoam"
    f.write_text(text)
    for src in (text, f, str(f), text.splitlines(keepends=True)):
        assert parse_log(src).n_steps == 2


def test_live_properties():
    p = LogParser()
    assert p.current_time is None and p.n_steps == 0 and p.courant_max is None
    lines = run([0.1, 0.2], [0.2, 0.4], end=False).splitlines()
    i_time2 = lines.index("Time = 0.2")
    p.feed_lines(lines[: i_time2 + 1])
    assert p.n_steps == 1 and p.current is not None and p.current_time == 0.2
    assert p.courant_max == 0.4 and p.n_parcels == 100 and p.solver == "MPPICFoam"
    assert not p.failed and not p.ended and p.phase == "step_start"
    p.feed_lines(lines[i_time2 + 1 :])
    assert p.n_steps == 2 and p.current is None
    p.feed_lines(FPE_STACK.splitlines())
    assert p.failed and p.summary.floating_point_exception


def test_long_log_streams_in_bounded_memory():
    one = step(0.0, 0.01)
    n = 4000  # ~ 125k lines
    p = LogParser()
    p.feed_lines(header().splitlines())
    t0 = time.perf_counter()
    w = "--> FOAM Warning : \n    From function f()\n    in file x.C at line 1\n    again\n"
    for i in range(n):
        for ln in one.replace("Time = 0\n", f"Time = {i + 1}\n").splitlines():
            p.feed(ln)
        if i % 100 == 0:
            p.feed_lines(w.splitlines())
    elapsed = time.perf_counter() - t0
    s = p.finish()
    assert s.n_steps == n and s.records[-1].time == n and s.n_lines > 120_000
    assert len(s.tail) <= 20 and len(s.warnings) == 1 and s.warnings[0].count == n // 100
    assert elapsed < 15, elapsed  # ~1-2 s here; generous for a loaded 2-core machine


def test_json_roundtrip_with_nonfinite(tmp_path):
    text = run([0.1]) + step(0.2, float("inf"), residual="nan", momentum="nan")
    s = parse_log(text + FATAL_IO)
    p = write_series_json(tmp_path / "s.json", s)
    raw = p.read_text()
    assert "NaN" not in raw and "Infinity" not in raw
    json.loads(raw, parse_constant=lambda c: pytest.fail(f"non-strict JSON constant {c}"))
    back = read_series_json(p)
    assert isinstance(back, LogSummary) and back.n_steps == 2
    assert back.records[0] == s.records[0]
    assert math.isinf(back.records[1].courant_max) and math.isnan(back.records[1].linear_momentum)
    assert back.fatal == s.fatal and back.warnings == s.warnings
    assert back.records[0].fates["outlet"]["escape"] == (0, 0.0)  # tuples restored
    (tmp_path / "x.json").write_text('{"format": "other"}')
    with pytest.raises(ValueError):
        read_series_json(tmp_path / "x.json")


def test_to_columns():
    text = header() + step(0.1, 0.2, subcycles=3) + step(0.2, None, alpha=None, escape=(1, 0.1))
    cols = to_columns(parse_log(text).records)
    assert cols["time"].tolist() == [0.1, 0.2]
    assert cols["courant_max"][0] == 0.2 and np.isnan(cols["courant_max"][1])
    assert cols["subcycles"][0] == 3 and np.isnan(cols["subcycles"][1])
    assert np.isnan(cols["alpha_max"][1]) and cols["alpha_max"][0] == 0.4
    assert cols["fate:outlet:escape:number"].tolist() == [0, 1]
    assert cols["escaped_mass"].tolist() == [0, 0.1]
    assert cols["has_nan"].dtype == bool and cols["complete"].all()
    assert to_columns([])["time"].shape == (0,)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.text(max_size=80), max_size=40), st.integers(0, 3))
def test_parser_never_raises_on_garbage(lines, cut):
    base = run([0.1, 0.2]).splitlines()
    p = LogParser()
    p.feed_lines(base[: len(base) * cut // 3] + lines + base[len(base) * cut // 3 :])
    s = p.finish()
    assert s.n_lines >= len(base)


def test_parallel_fatal_prefers_master_copy():
    rank1 = FATAL_IO.replace(
        "file: /nonexistent/case/constant/kinematicCloudProperties.subModels from line 60 to line"
        " 181.",
        "file: IOstream.subModels at line 0.",
    )
    s = parse_log(header(nprocs=2) + prefixed(rank1, 1) + prefixed(FATAL_IO, 0))
    assert s.fatal_count == 1 and s.fatal.rank == 0 and s.fatal.line_start == 60
    s = parse_log(header(nprocs=2) + prefixed(FATAL_IO, 0) + prefixed(rank1, 1))
    assert s.fatal_count == 1 and s.fatal.rank == 0 and s.fatal.line_end == 181


def test_parallel_fatal_blocks_interleaved():
    # as seen in a real 2-rank log: rank 1's whole block lands inside rank 0's, and rank 0's
    # "file:" line gets rank 1's prefix glued to its end
    text = header(nprocs=2) + (
        "[0] \n[0] --> FOAM FATAL IO ERROR: \n[0] Unknown patchInteractionModel type x\n\n"
        "Valid patchInteractionModel types :\n5(localInteraction none)\n[0] \n"
        "[0] file: /c/constant/kinematicCloudProperties.subModels from line 60 to line 181.[1] \n"
        "[1] \n[1] --> FOAM FATAL IO ERROR: \n[1] Unknown patchInteractionModel type x\n\n"
        "Valid patchInteractionModel types :\n5(localInteraction none)\n[1] \n"
        "[1] file: IOstream.subModels at line 0.\n[1] \n"
        "[1]     From function New(const dictionary&)\n[1]     in file PIMNew.C at line 49.\n"
        "[1] \nFOAM parallel run aborting\n[1] \n\n[0] \n"
        "[0]     From function New(const dictionary&)\n[0]     in file PIMNew.C at line 49.\n"
        "[0] \nFOAM parallel run aborting\n"
        "[0] #0  Foam::error::printStack(Foam::Ostream&)[1] #0  Foam::error::printStack at ??:?\n"
    )
    s = parse_log(text)
    assert s.fatal_count == 1 and s.fatal.rank == 0
    assert s.fatal.message == (
        "Unknown patchInteractionModel type x\n\nValid patchInteractionModel types :\n"
        "5(localInteraction none)"
    )
    assert (s.fatal.file, s.fatal.scope) == ("/c/constant/kinematicCloudProperties", "subModels")
    assert (s.fatal.line_start, s.fatal.function) == (60, "New(const dictionary&)")
    assert s.exit_message == "FOAM parallel run aborting" and s.stack_trace


@pytest.mark.parametrize("garble", ["split_line", "mid_line"])
def test_parallel_fatal_copies_garbled_mid_line(garble):
    # two patterns seen in real 2-rank v1912 logs (CI, 2026-12): rank 0's "in file" line broken
    # in two by a newline, and rank 1's "in file" line with rank 0's stack trace inside it
    src = "/build/src/lagrangian/PatchInteractionModelNew.C"
    fn = "[0]     From function static Foam::autoPtr<P> Foam::P::New(const dictionary&)\n"
    if garble == "split_line":
        in0, in1 = f"[0]     in file {src}\n at line 49.\n", f"[1]     in file {src} at line 49.\n"
    else:
        in0 = f"[0]     in file {src} at line 49.\n"
        in1 = f"[1]     in file [0] #0  {src} at line Foam::error::printStack(Foam::Ostream&)49.\n"
    block = (
        "[{r}] --> FOAM FATAL IO ERROR: \n[{r}] Unknown patchInteractionModel type x\n\n"
        "Valid patchInteractionModel types :\n5(localInteraction none)\n[{r}] \n"
        "[{r}] file: {file}\n[{r}] \n"
    )
    text = (
        header(nprocs=2)
        + block.format(
            r=0, file="/c/constant/kinematicCloudProperties.subModels from line 60 to line 181."
        )
        + fn
        + in0
        + "[0] \nFOAM parallel run aborting\n[0] \n[1] \n"
        + block.format(r=1, file="IOstream.subModels at line 0.")
        + fn.replace("[0]", "[1]")
        + in1
        + "[1] \nFOAM parallel run aborting\n[1] \n"
    )
    s = parse_log(text)
    assert s.fatal_count == 1 and s.fatal.rank == 0 and s.fatal.line_start == 60
    assert s.fatal.source == f"{src} at line 49"


def _two_rank_fatal(msg0: str, fn0: str, msg1: str, fn1: str, src: str) -> str:
    block = (
        "[{r}] --> FOAM FATAL ERROR: \n[{r}] {msg}\n[{r}] \n"
        "[{r}]     From function {fn}\n[{r}]     in file {src} at line {line}.\n"
        "[{r}] \nFOAM parallel run aborting\n[{r}] \n"
    )
    return (
        header(nprocs=2)
        + block.format(r=0, msg=msg0, fn=fn0, src=src, line=49)
        + block.format(r=1, msg=msg1, fn=fn1, src=src, line=77)
    )


def test_parallel_fatal_copy_matched_by_source_only():
    # rank 1's message lost and its function line garbled by rank 0's interleaved output: the
    # source file is the only identifier left, and only the function contradicts it
    src = "/build/src/lagrangian/PatchInteractionModelNew.C"
    fn = "Foam::P::New(const dictionary&)"
    garbled = "Foam::P::New(const dic[0] tionary&)"
    s = parse_log(_two_rank_fatal("Unknown patchInteractionModel type x", fn, "", garbled, src))
    assert s.fatal_count == 1 and s.fatal.rank == 0
    assert s.fatal.message == "Unknown patchInteractionModel type x"
    # message garbled as well: nothing tells it from two errors of one file, so it counts as
    # two (never merge what may be distinct); the first one is kept
    two = _two_rank_fatal("Unknown patchInteractionModel type x", fn,
                          "Unknown patchInteraction[0] [0] ModelType", garbled, src)  # fmt: skip
    s = parse_log(two)
    assert s.fatal_count == 2 and s.fatal.message == "Unknown patchInteractionModel type x"


def test_parallel_distinct_fatal_errors_of_one_source_file_stay_distinct():
    # different message and different function, only the file in common: two errors
    src = "/build/src/lagrangian/KinematicCloud.C"
    text = _two_rank_fatal(
        "Parcel lost at the wall", "Foam::K::move()",
        "Cannot find the cell of a parcel", "Foam::K::locate()", src,
    )  # fmt: skip
    s = parse_log(text)
    assert s.fatal_count == 2 and s.fatal.rank == 0
    assert s.fatal.message == "Parcel lost at the wall"


_R0 = (
    "[0] Unknown patchInteractionModel type x\n\nValid patchInteractionModel types :\n"
    "5(localInteraction none)\n[0] \n"
    "[0] file: /c/constant/kinematicCloudProperties.subModels from line 60 to line 181.\n"
    "[0] \n[0]     From function Foam::P::New(const dictionary&)\n"
    "[0]     in file /build/src/PatchInteractionModelNew.C at line 49.\n[0] \n"
    "FOAM parallel run aborting\n[0] \n"
)
_R1 = (
    "[1] --> FOAM FATAL IO ERROR: \n[1] Unknown patchInteractionModel type x\n\n"
    "Valid patchInteractionModel types :\n5(localInteraction none)\n[1] \n"
    "[1] file: IOstream.subModels at line 0.\n[1] \n"
    "[1]     From function Foam::P::New(const dictionary&)\n"
    "[1]     in file /build/src/PatchInteractionModelNew.C at line 49.\n[1] \n"
    "FOAM parallel run aborting\n[1] \n"
)


@pytest.mark.parametrize(
    "text",
    [
        # real 2-rank v1912 logs: rank 0's header inside rank 1's stack-trace line
        _R1 + "[1] #0  Foam::error::printStack(Foam::Ostream&)[0] --> FOAM FATAL IO ERROR:\n" + _R0,
        # rank 1's lone prefix in front of rank 0's first message line
        "[0] --> FOAM FATAL IO ERROR: \n[1] " + _R0 + _R1,
    ],
    ids=["header-inside-stack-line", "prefix-before-message"],
)
def test_parallel_fatal_embedded_rank_prefixes(text):
    s = parse_log(header(nprocs=2) + text)
    assert s.fatal_count == 1 and s.fatal.rank == 0 and s.fatal.line_start == 60
    assert s.fatal.message.startswith("Unknown patchInteractionModel type x")
