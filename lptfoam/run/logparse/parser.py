"""The line-by-line state machine that reads a v1912 solver log (live or finished).

Only the master (unprefixed or rank 0) feeds header and step data; warnings, fatal errors and
stack traces of every rank are read and de-duplicated (see the package docstring).  This module
splits parallel output into each rank's lines and hands each line to the reader of its kind of
record: :mod:`.header`, :mod:`.steps`, :mod:`.fatal`, :mod:`.warning`, :mod:`.stack`.
"""

from __future__ import annotations

import os
import re
from collections import deque
from collections.abc import Iterable

from .fatal import EXITING, FATAL, FatalBlocks
from .header import header_entry, is_header_end
from .records import FatalError, LogSummary, StepRecord
from .stack import StackTraces, signal_name
from .steps import StepLines
from .warning import WARNING, WarningBlocks

__all__ = ["LogParser", "parse_log"]

_RANK = re.compile(r"^\[(\d+)\] ?")
_GLUED = re.compile(r"\[\d+\] ?$")
_RANK_ANYWHERE = re.compile(r"\[\d{1,5}\] ")
_MPI_SIG = re.compile(r"(?:exited on signal|Signal:)\s*(?:[A-Za-z ]*\()?(\d+)")
_MPI_SIG2 = re.compile(r"Signal: [^(]*\((\d+)\)")

_MAX_LINE = 20000  # characters of one line that are looked at
_TAIL = 20


class LogParser:
    """Line-by-line state machine.  ``feed`` returns a StepRecord when a step completes."""

    def __init__(self) -> None:
        self._s = LogSummary()
        self._steps = StepLines(self._s)
        self._fatals = FatalBlocks(self._s)
        # unprefixed lines of a fatal block belong to the rank that printed last
        self._last_rank: int | None = None
        self._warnings = WarningBlocks(self._s)
        self._stacks = StackTraces(self._s)
        self._tail: deque[str] = deque(maxlen=_TAIL)

    # -- public state ----------------------------------------------------------------------
    @property
    def summary(self) -> LogSummary:
        """Live summary (records so far; the step in progress is not included)."""
        self._s.tail = list(self._tail)
        return self._s

    @property
    def records(self) -> list[StepRecord]:
        return self._s.records

    @property
    def current(self) -> StepRecord | None:
        """The step being parsed (its Time line was seen, its ExecutionTime line not yet)."""
        return self._steps.cur

    @property
    def current_time(self) -> float | None:
        cur = self._steps.cur
        if cur is not None:
            return cur.time
        return self._s.last_time

    @property
    def n_steps(self) -> int:
        return len(self._s.records)

    @property
    def courant_max(self) -> float | None:
        """Most recent Courant max (also one printed for a step that has not started yet)."""
        steps = self._steps
        if steps.pending_courant is not None:
            return steps.pending_courant[1]
        if steps.cur is not None and steps.cur.courant_max is not None:
            return steps.cur.courant_max
        last = self._s.last
        return last.courant_max if last else None

    @property
    def n_parcels(self) -> int | None:
        for r in (self._steps.cur, self._s.last):
            if r is not None and r.n_parcels is not None:
                return r.n_parcels
        return None

    @property
    def has_nan(self) -> bool:
        return self._s.has_nan

    @property
    def ended(self) -> bool:
        return self._s.ended

    @property
    def fatal(self) -> FatalError | None:
        return self._s.fatal

    @property
    def failed(self) -> bool:
        """A fatal error, a signal handler stack trace or an MPI abort was seen."""
        s = self._s
        return bool(s.fatal or s.stack_trace or s.floating_point_exception or s.mpi_abort)

    @property
    def solver(self) -> str | None:
        return self._s.solver

    @property
    def phase(self) -> str | None:
        return self._s.last_phase

    # -- feeding ---------------------------------------------------------------------------
    def feed(self, line: str) -> StepRecord | None:
        """Parse one line (a trailing newline is fine; embedded newlines are split)."""
        if "\n" in line.rstrip("\r\n"):
            rec = None
            for part in line.splitlines():
                r = self._feed1(part)
                rec = r or rec
            return rec
        return self._feed1(line)

    def feed_lines(self, lines: Iterable[str]) -> list[StepRecord]:
        out = []
        for ln in lines:
            r = self._feed1(ln)
            if r is not None:
                out.append(r)
        return out

    def finish(self) -> LogSummary:
        """End of input: flush a step that was cut off and close open blocks."""
        self.close_blocks()
        steps = self._steps
        if steps.cur is not None:
            steps.cur.complete = False
            steps.complete_step()
        if steps.pending_courant is not None:
            self._s.trailing_courant_mean, self._s.trailing_courant_max = steps.pending_courant
            steps.pending_courant = None
        if steps.in_header and self._s.build is not None and self._s.trap_fpe is None:
            self._s.trap_fpe = False
        return self.summary

    # -- internals -------------------------------------------------------------------------
    def _feed1(self, raw: str) -> StepRecord | None:
        self._s.n_lines += 1
        if (self._s.n_procs or 1) > 1 and "] " in raw:
            # ranks write to one pipe and MPI interleaves even inside lines: "...Ostream&)[0]
            # --> FOAM FATAL IO ERROR", "[1] [0] Unknown ...": each rank prefix after the start
            # of the line begins that rank's own line
            cuts = [m.start() for m in _RANK_ANYWHERE.finditer(raw) if m.start() > 0]
            if cuts:
                rec = None
                for a, b in zip([0, *cuts], [*cuts, len(raw)], strict=True):
                    rec = self._feed_part(raw[a:b]) or rec
                return rec
        return self._feed_part(raw)

    def _feed_part(self, raw: str) -> StepRecord | None:
        s = self._s
        line = raw.rstrip("\r\n")
        if len(line) > _MAX_LINE:
            line = line[:_MAX_LINE]
        rank: int | None = None
        m = _RANK.match(line)
        if m:
            rank = int(m.group(1))
            line = line[m.end() :]
            self._last_rank = rank
        if line.endswith(("] ", "]")) and "[" in line:  # another rank's prefix glued on
            line = _GLUED.sub("", line)
        stripped = line.strip()
        frank = rank if rank is not None else self._last_rank  # owner for fatal blocks
        if stripped:
            self._tail.append(stripped if rank is None else f"[{rank}] {stripped}")

        # stack trace lines (anywhere in the line: parallel traces interleave)
        if (
            "#" in line
            and ("Foam::" in line or " in /" in line or "??" in line)
            and self._stacks.line(line, rank)
        ):
            return None
        if "printStack" in line:
            self._stacks.start(rank)
            return None

        # fatal / warning blocks
        if "--> FOAM" in line:
            mf = FATAL.search(line)
            if mf:
                self._warnings.close()
                self._fatals.start(frank, mf)
                return None
            mw = WARNING.search(line)
            if mw:
                self._warnings.start(rank, mw)
                return None
        fatals = self._fatals
        if frank in fatals.open and fatals.line(frank, line, stripped):
            return None
        warnings = self._warnings
        if warnings.open is not None and warnings.line(rank, line, stripped):
            return None

        me = EXITING.match(stripped)
        if me:
            s.exit_message = s.exit_message or me.group(1)
            return None
        if "MPI_ABORT was invoked" in line:
            s.mpi_abort = True
            return None
        if "Floating point exception" in line and ("Signal:" in line or "exited on" in line):
            s.floating_point_exception = True
        if "exited on signal" in line or line.startswith("[") and "Signal:" in line:
            ms = _MPI_SIG2.search(line) or _MPI_SIG.search(line)
            if ms and s.signal is None:
                s.signal = signal_name(int(ms.group(1)))
            return None

        # only the master (unprefixed or rank 0) feeds header and step data
        if rank not in (None, 0):
            return None
        steps = self._steps
        if steps.in_header:
            if header_entry(s, stripped):
                return None
            if is_header_end(stripped):
                steps.end_header()
        return steps.line(line, stripped)

    def close_blocks(self) -> None:
        """Close the open warning and fatal blocks (the end of one captured stream)."""
        self._warnings.close()
        self._fatals.close_all()


# --------------------------------------------------------------------------------------------
# convenience


def _iter_source(src: str | os.PathLike[str] | Iterable[str]) -> Iterable[str]:
    if isinstance(src, os.PathLike) or (
        isinstance(src, str) and "\n" not in src and len(src) < 4096 and os.path.isfile(src)
    ):
        with open(src, encoding="utf-8", errors="replace") as fh:
            yield from fh
    elif isinstance(src, str):
        yield from src.splitlines()
    else:
        yield from src


def parse_log(
    source: str | os.PathLike[str] | Iterable[str],
    stderr: str | os.PathLike[str] | Iterable[str] | None = None,
) -> LogSummary:
    """Parse a whole log: a path, the log text, or an iterable of lines.

    ``stderr`` (optional) is parsed after ``source`` when the two streams were captured apart
    (fatal errors and stack traces go to stderr).
    """
    p = LogParser()
    for ln in _iter_source(source):
        p.feed(ln)
    if stderr is not None:
        p.close_blocks()
        for ln in _iter_source(stderr):
            p.feed(ln)
    return p.finish()
