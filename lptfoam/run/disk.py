"""A run that cannot write: a full disk or a refused permission as a diagnosis, not a traceback.

Two sources: lptfoam's own writes (:class:`~lptfoam.foam.atomic.WriteFailed`, with the folder
and the bytes needed), and the solver's. v1912 stops on a write it cannot complete with
``FOAM FATAL IO ERROR: error in IOstream "<file>" for operation <an Ostream operation>``
(``IOstream::check``; the same text for a file it could not open), exit code 1. On a disk that
also holds the log, that message is lost with the rest of the log, so the free space itself is
the evidence: a run stops, or is refused, when the file system has less room than one more
written time of the case takes (the size of its latest time folder).
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
from pathlib import Path

from lptfoam.foam.atomic import WriteFailed, free_bytes
from lptfoam.foam.casedir import common_times, list_processor_dirs

from .diagnose import Diagnosis
from .logparse import LogSummary
from .process import StepResult
from .timefolders import _time_dirs

__all__ = [
    "DISK_FULL",
    "WRITE_KINDS",
    "check_space",
    "disk_watch",
    "solver_write_failure",
    "space_needed",
    "write_failure",
]

#: diagnosis kind of each :class:`WriteFailed` kind (made by the runner, like ``interrupted``)
WRITE_KINDS = {
    "disk full": "disk_full",
    "disk quota exceeded": "disk_full",
    "permission denied": "permission_denied",
    "read-only file system": "permission_denied",
}
DISK_FULL = "disk full"  # the stop reason of the live watch (StepResult.stopped)

# the file may be cut off with the log (the operation too): what is there is used
_IOSTREAM = re.compile(r'error in IOstream "?([^"\n]*?)(?:"? for operation (.*)|"?$)', re.M)


def write_failure(err: WriteFailed, what: str, case: Path) -> Diagnosis:
    """The diagnosis of ``err``; ``what`` says what could not be done."""
    kind = WRITE_KINDS[err.kind]
    if kind == "disk_full":
        cause = f"the file system holding {err.folder} has no room left ({err.kind})"
        sug = (
            "free space on it (or move the case to a larger file system), then continue with:"
            f" lptfoam run {case} --resume (the time folders written so far are kept)"
        )
    else:
        cause = f"this user may not write in {err.folder} ({err.kind})"
        sug = f"make {err.folder} writable for this user, or copy the case to a folder you own"
    free = free_bytes(err.folder)
    evidence = {"folder": str(err.folder), "needed_bytes": err.needed, "free_bytes": free}
    return Diagnosis(
        ok=False, kind=kind, message=f"{what}: {err}", cause=cause, suggestion=sug,
        evidence=evidence,
    )  # fmt: skip


def space_needed(case: Path, start: float) -> int:
    """Bytes of the latest written time (after ``start``, else the start time): what the
    solver's next write needs at least."""
    procs = list_processor_dirs(case, refuse_collated=False)
    dirs = procs if procs and common_times(procs) else [case]
    times = common_times(dirs) if len(dirs) > 1 else _time_dirs(case)
    later = [t for t in times if t[0] > start] or times
    if not later:
        return 0
    name = later[-1][1]
    return sum(_tree_bytes(d / name) for d in dirs)


def _tree_bytes(folder: Path) -> int:
    total = 0
    for root, _, files in os.walk(folder):
        for f in files:
            with contextlib.suppress(OSError):  # gone meanwhile
                total += os.lstat(os.path.join(root, f)).st_size
    return total


def _full(folder: Path, needed: int) -> WriteFailed | None:
    """A ``disk full`` failure when ``folder``'s file system has less than ``needed`` bytes."""
    free = free_bytes(folder)
    if free is None or free >= max(needed, 1):
        return None
    return WriteFailed("disk full", folder, needed, _oserror(errno.ENOSPC))


def check_space(case: Path, start: float) -> WriteFailed | None:
    """Before a run: is there room for one more written time? (a full disk is said at once)."""
    return _full(case, space_needed(case, start))


def disk_watch(case: Path) -> str | None:
    """For :func:`~lptfoam.run.process.run_step`'s ``watch``: stop when no byte is left."""
    free = free_bytes(case)
    return DISK_FULL if free is not None and free == 0 else None


def solver_write_failure(
    case: Path, summary: LogSummary, step: StepResult, start: float
) -> WriteFailed | None:
    """Why the solver could not write, when that is why it failed (None: it is not).

    Stopped by the live watch, or failed on a file system without a byte left; OpenFOAM's
    IOstream error on a file it could not write, with too little room (or no permission) in
    that file's folder; or a failed run whose log was cut off without a message, on a file
    system without room for another written time.
    """
    if step.stopped == DISK_FULL:
        needed = space_needed(case, start)
        return _full(case, needed) or WriteFailed("disk full", case, needed, _oserror(errno.ENOSPC))
    failed = step.returncode not in (0, None) or step.stalled or not summary.ended
    if not failed or step.interrupted or step.timed_out or step.stopped:
        return None  # a success, or stopped by lptfoam for a reason of its own
    needed = space_needed(case, start)
    if free_bytes(case) == 0:  # nothing could be written: whatever the log says, that is why
        return _full(case, needed)
    fatal = summary.fatal
    m = _IOSTREAM.search(fatal.message) if fatal is not None else None
    if m is not None:
        if "Istream" in (m.group(2) or ""):
            return None  # a file it could not read
        folder = Path(m.group(1)).parent
        while not folder.is_dir() and folder != folder.parent:
            folder = folder.parent
        return _refused(folder) or _full(folder, needed)
    cut_off = fatal is None and not summary.stack_trace and summary.signal is None
    return _full(case, needed) if cut_off else None


def _refused(folder: Path) -> WriteFailed | None:
    """A ``read-only file system`` or ``permission denied`` failure for ``folder``, if so."""
    try:
        if os.statvfs(folder).f_flag & os.ST_RDONLY:
            return WriteFailed("read-only file system", folder, None, _oserror(errno.EROFS))
    except OSError:
        return None
    if not os.access(folder, os.W_OK):
        return WriteFailed("permission denied", folder, None, _oserror(errno.EACCES))
    return None


def _oserror(code: int) -> OSError:
    return OSError(code, os.strerror(code))
