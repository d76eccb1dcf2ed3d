"""Rules on the numerics of the carrier solution: a floating point exception, nan/inf in the
log or in the written results, a Courant number that diverged.
"""

from __future__ import annotations

from .diagnosis import Diagnosis
from .evidence import _fmt
from .facts import Facts
from .hints import _blowup_hints, _stack_location


def floating_point_exception(f: Facts) -> Diagnosis | None:
    s, rc = f.s, f.rc
    if not (rc in (136, -8) or s.floating_point_exception or f.killed_signal == 8):
        return None
    loc = _stack_location(s)
    msg = f"floating point exception (SIGFPE, rc {rc}) at {f.t_str}" + (f" in {loc}" if loc else "")
    if f.diverging:
        cause = f"the solution diverged before the crash: Courant max rose to {_fmt(f.co)}" + (
            f" (x{_fmt(f.growth)} over the last steps)" if f.growth and f.growth > 10 else ""
        )
    elif s.n_steps <= 1:
        cause = "the very first time step produced an invalid number (too large a time step)"
    else:
        cause = "an invalid arithmetic operation (division by zero / overflow) in the solver"
    return f.out(
        "floating_point_exception",
        msg,
        cause,
        "; ".join(_blowup_hints(s, f.ctx, f.courant_limit)),
    )


def nonfinite_written(f: Facts) -> Diagnosis | None:
    """NaN/inf in the written fields or cloud while the log looked normal."""
    bad_files = {k: v for k, v in (f.wr.get("nonfinite") or {}).items() if v}
    if not bad_files or f.s.has_nan:
        return None
    f.ev["nonfinite"] = bad_files
    listed = ", ".join(f"{k} ({v})" for k, v in list(bad_files.items())[:6])
    return f.out(
        "nan",
        f"non-finite values (nan/inf) in the results written at t = {f.wr.get('time')}: " + listed,
        "the solution became invalid although the solver log looked normal",
        "; ".join(_blowup_hints(f.s, f.ctx, f.courant_limit)),
    )


def nan_in_log(f: Facts) -> Diagnosis | None:
    s = f.s
    if not s.has_nan:
        return None
    t_nan = f"Time = {_fmt(s.first_nan_time)}" if s.first_nan_time is not None else f.t_str
    msg = f"nan/inf in the solver output from {t_nan}: {s.first_nan_line}"
    cause = "the solution became invalid"
    if s.trap_fpe is False:
        cause += (
            "; floating point trapping was off (FOAM_SIGFPE=false), so the run went on with"
            " NaN instead of stopping"
        )
    sug = "; ".join(_blowup_hints(s, f.ctx, f.courant_limit))
    if s.trap_fpe is False:
        sug += "; keep FOAM_SIGFPE enabled so it stops at the first invalid operation"
    return f.out("nan", msg, cause, sug)


def divergence(f: Facts) -> Diagnosis | None:
    """Courant max past the limit, or grown >= 1e3x to >= 1 (rc 0 is not a success then)."""
    if not f.diverging:
        return None
    growth = f.growth
    msg = (
        f"the solution diverged: Courant max {_fmt(f.co)} (limit {_fmt(f.courant_limit)})"
        f" at {f.t_str}"
        + (f", growing x{_fmt(growth)} over the last steps" if growth and growth > 10 else "")
        + (f", although the solver returned rc {f.rc}" if f.rc == 0 else "")
    )
    return f.out(
        "divergence",
        msg,
        "the carrier velocity field blew up",
        "; ".join(_blowup_hints(f.s, f.ctx, f.courant_limit)),
    )
