"""Signal-handler stack traces of a solver log (``printStack``, ``#3  Foam::sigFpe::...``),
and the names of the signals that end a run."""

from __future__ import annotations

import re
import signal as _signal

from .records import LogSummary

__all__ = ["StackTraces", "signal_name"]

_STACK = re.compile(r"#(\d+)\s+(.*)$")
_SIGHANDLERS = {
    "sigFpe::sigHandler": "SIGFPE",
    "sigSegv::sigHandler": "SIGSEGV",
    "sigInt::sigHandler": "SIGINT",
    "sigQuit::sigHandler": "SIGQUIT",
    "sigStopAtWriteNow::sigHandler": "SIGTERM",
    "sigWriteNow::sigHandler": "SIGUSR1",
}
_MAX_FRAMES = 60


def signal_name(num: int) -> str:
    try:
        return _signal.Signals(num).name
    except ValueError:
        return f"signal {num}"


class StackTraces:
    """Marks ``summary.stack_trace`` and the signal its handler names; keeps the frames of the
    first rank that printed a trace (parallel traces interleave)."""

    def __init__(self, summary: LogSummary) -> None:
        self._s = summary
        self._rank: int | None | str = "unset"

    def start(self, rank: int | None) -> None:
        s = self._s
        s.stack_trace = True
        if self._rank == "unset":
            self._rank = rank

    def line(self, line: str, rank: int | None) -> bool:
        """Consume a frame line of a trace; False if ``line`` is not one."""
        m = _STACK.search(line)
        if not m:
            return False
        s = self._s
        body = m.group(2)
        if "printStack" in line:
            self.start(rank)
        for k, name in _SIGHANDLERS.items():
            if k in line:
                s.signal = s.signal or name
                if name == "SIGFPE":
                    s.floating_point_exception = True
        if not s.stack_trace:
            return False
        if rank == self._rank and len(s.stack_frames) < _MAX_FRAMES:
            fn = body.split("(")[0].strip()
            fn = re.sub(r"\s+(?:at|in)\s+\S+$", "", fn).strip() or "?"
            s.stack_frames.append(fn)
        return True
