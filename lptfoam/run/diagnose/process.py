"""Rules on how the solver process ended: stopped by the runner (stall, timeout, divergence),
an OpenFOAM fatal error, a crash or a signal, an error exit, or a run that did not finish.
"""

from __future__ import annotations

from .diagnosis import Diagnosis
from .evidence import _dt, _fmt, _signal_name
from .facts import Facts
from .hints import _blowup_hints, _fatal_advice, _tau_hint


def stall_or_timeout(f: Facts) -> Diagnosis | None:
    """The runner stopped it: no new time step for too long, or the wall-clock limit."""
    s, ctx, ev = f.s, f.ctx, f.ev
    if not (f.stalled or f.timed_out or f.rc == 124):
        return None
    kind = "stall" if f.stalled else "timeout"
    what = (
        "the solver made no progress (no new time step)"
        + (f" for {_fmt(float(ctx['stall_timeout']))} s" if ctx.get("stall_timeout") else "")
        if f.stalled
        else "the run hit its wall-clock limit"
    )
    msg = f"{what} at {f.t_str}" + (f" (endTime {_fmt(f.end_time)})" if f.end_time else "")
    if s.last_phase:
        msg += f", while in phase '{s.last_phase}'"
    causes, sugs = [], []
    if f.diverging:
        causes.append(f"the solution was diverging (Courant max {_fmt(f.co)})")
        sugs += _blowup_hints(s, ctx, f.courant_limit)
    if f.sub:
        causes.append("collision sub-cycling exploded")
        sugs.append(f.sub)
    if f.stalled and s.last_phase == "cloud" and not causes:
        causes.append(
            "stuck inside the cloud evolution (parcel tracking): seen in v1912 when delta_t"
            " is too large for the parcel dynamics (MPPICFoam column at deltaT 0.02)"
        )
        sugs += [_tau_hint(s, ctx) or "reduce deltaT (e.g. 5-10x)"]
    if not causes:
        rate = ev.get("sim_seconds_per_wall_second")
        if rate and f.end_time and s.last_time is not None:
            first = s.records[0].time
            need = (f.end_time - first) / rate
            causes.append(
                f"the run is slow: {_fmt(rate)} simulated s per wall s; reaching endTime"
                f" needs ~{_fmt(need)} s of wall time"
            )
            ev["wall_time_needed"] = need
            sugs.append(
                f"allow >= {_fmt(need * 1.2)} s, shorten endTime, coarsen the mesh or use"
                " fewer parcels (larger nParticle)"
            )
        else:
            causes.append("slow progress or a hang (no divergence seen in the log)")
            sugs.append(
                "check the last output; reduce deltaT if it hangs in the cloud step, raise"
                " the timeout if it is just slow"
            )
    return f.out(kind, msg, "; ".join(causes), "; ".join(sugs))


def runner_stop(f: Facts) -> Diagnosis | None:
    """Never diagnoses: the runner stopped a diverging solver, so its SIGTERM exit code is not
    a kill; the rules after this one see no exit code."""
    s = f.s
    if f.stopped in ("divergence", "nan") and not s.floating_point_exception and s.fatal is None:
        f.notes.append(f"lptfoam stopped the solver ({f.stopped}; exit code {f.rc})")
        f.rc = None
    return None


def fatal_error(f: Facts) -> Diagnosis | None:
    """A ``FOAM FATAL (IO) ERROR`` block: OpenFOAM's own message, and advice from it."""
    s = f.s
    if s.fatal is None:
        return None
    cause, sug = _fatal_advice(s)
    head = "FOAM FATAL IO ERROR" if s.fatal.io else "FOAM FATAL ERROR"
    msg = f"{head} (rc {f.rc}): {s.fatal.message}"
    if s.fatal.location:
        msg += f"\n[{s.fatal.location}]"
    return f.out("fatal_error", msg, cause, sug)


def segmentation_fault(f: Facts) -> Diagnosis | None:
    s = f.s
    if s.signal != "SIGSEGV":
        return None
    loc = next((fr for fr in s.stack_frames[2:] if fr.startswith("Foam::")), None)
    return f.out(
        "fatal_error",
        f"segmentation fault (rc {f.rc}) at {f.t_str}" + (f" in {loc}" if loc else ""),
        "the solver crashed (invalid memory access), often after the solution went bad"
        if f.diverging
        else "the solver crashed (invalid memory access)",
        "; ".join(_blowup_hints(s, f.ctx, f.courant_limit))
        if f.diverging
        else "check the case set-up at the failing function; rerun with -dry-run",
    )


def _signal_of(f: Facts) -> int | None:
    """The signal that ended the solver: given by the caller, or read from the exit code."""
    sig = f.killed_signal
    if sig is None and f.rc is not None:
        if f.rc < 0:
            sig = -f.rc
        elif f.rc > 128:  # shell convention 128 + signal
            sig = f.rc - 128
    return sig


def aborted(f: Facts) -> Diagnosis | None:
    """SIGABRT without a FATAL block: OpenFOAM (or MPI) aborted itself."""
    s = f.s
    if _signal_of(f) != 6:
        return None
    return f.out(
        "fatal_error",
        f"the solver aborted (SIGABRT, rc {f.rc}) at {f.t_str}; last output: "
        + " | ".join(s.tail[-3:]),
        "an internal abort without a FOAM FATAL message (see the stack trace)"
        if s.stack_trace
        else "an internal abort without a FOAM FATAL message",
        "see the end of the log; rerun with -dry-run to check the set-up",
    )


def killed(f: Facts) -> Diagnosis | None:
    sig = _signal_of(f)
    if sig is None:
        return None
    name = _signal_name(sig)
    msg = f"the solver was killed by {name} (rc {f.rc}) at {f.t_str}"
    if sig == 9:
        cause = "killed from outside: an explicit kill, the batch system or the OOM killer"
        sug = "check memory (dmesg for 'Out of memory'); " + (
            f"{f.ev['n_parcels']} parcels: use fewer (larger nParticle) or run in parallel"
            if f.ev.get("n_parcels")
            else "reduce the parcel count or run in parallel"
        )
    else:
        cause = f"terminated by {name}"
        sug = "rerun; if it recurs check the job scheduler / resource limits"
    if f.diverging:
        cause += f"; the solution was already diverging (Courant max {_fmt(f.co)})"
        sug += "; " + "; ".join(_blowup_hints(f.s, f.ctx, f.courant_limit))
    return f.out("killed", msg, cause, sug)


def error_exit(f: Facts) -> Diagnosis | None:
    """Any other non-zero exit code, without a fatal message or a signal."""
    s = f.s
    if f.rc in (0, None):
        return None
    tail = " | ".join(s.tail[-3:])
    if s.mpi_abort or s.exit_message:
        cause = "the solver aborted (" + (s.exit_message or "MPI_ABORT") + ")"
    elif s.n_lines == 0:
        cause = "the solver printed nothing (not started? wrong command or environment)"
    else:
        cause = "the solver exited with an error code but printed no FOAM FATAL message"
    return f.out(
        "fatal_error",
        f"solver exited with code {f.rc} at {f.t_str}; last output: {tail}",
        cause,
        "see the end of the log; check that the solver, the case path and (for parallel)"
        " mpirun --allow-run-as-root / decomposePar are right",
    )


def incomplete(f: Facts) -> Diagnosis | None:
    """No exit code, no ``End``, or the last time short of ``end_time``."""
    s, rc, end_time = f.s, f.rc, f.end_time
    last = s.last
    tol = None
    if end_time is not None:
        dt = (last.delta_t if last and last.delta_t else None) or _dt(s, f.ctx)
        tol = 0.5 * dt if dt else 1e-6 * max(1.0, abs(end_time))
        tol = max(tol, 1e-9 * max(1.0, abs(end_time)))
    short = (
        end_time is not None
        and tol is not None
        and (s.last_time is None or s.last_time < end_time - tol)
    )
    if not (rc is None or not s.ended or short):
        return None
    if rc is None:
        msg = f"no return code: the run has not finished (log at {f.t_str})"
        cause = "still running, or its status was lost"
        sug = "wait for the process, or rerun"
    elif not s.ended:
        msg = f"the log stops at {f.t_str} without 'End' (rc {rc})"
        cause = "the log is truncated or the solver stopped without finishing"
        sug = "check that the whole log was captured; rerun"
    else:
        msg = f"the run ended at {f.t_str}, short of endTime {_fmt(end_time)}"
        cause = (
            "controlDict endTime/stopAt differ from the requested end time, or stopAt"
            " writeNow was triggered"
        )
        sug = f"set endTime {_fmt(end_time)} and stopAt endTime in system/controlDict"
    return f.out("incomplete", msg, cause, sug)
