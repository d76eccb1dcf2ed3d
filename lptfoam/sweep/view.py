"""One progress view for a whole sweep (both backends).

On a terminal: a rich progress bar of the sweep (finished cases plus the fraction done of each
running one) with the counts and the running cases; a line per finished case above it.
Elsewhere (CI logs, pipes): only the lines.
"""

from __future__ import annotations

from typing import Any

from lptfoam.sweep.cases import short


def one_line(text: Any, limit: int = 200) -> str:
    """A message on one line, cut to ``limit`` characters."""
    flat = " ".join(str(text).split())
    return flat if len(flat) <= limit else flat[: limit - 3] + "..."


def case_line(row: dict[str, Any], done: int, total: int) -> str:
    params = ", ".join(f"{k}={short(v)}" for k, v in (row.get("params") or {}).items())
    wall = row.get("wall_time")
    took = f" in {wall:.1f} s" if isinstance(wall, int | float) else ""
    status = row.get("status")
    kind = row.get("kind")
    if status != "ok":
        what = f"FAILED ({kind}: {one_line(row.get('message'))})"
    else:
        what = "ok" if kind in (None, "success") else f"ok ({kind}: {one_line(row.get('message'))})"
    return f"[{done}/{total}] {row['case_id']} ({params}): {what}{took}"


class SweepView:
    """Call :meth:`update` with the store's rows; :meth:`finished` for each finished case."""

    def __init__(self, title: str, total: int, *, quiet: bool = False, console: Any = None):
        from rich.console import Console

        self.total = total
        self.quiet = quiet
        self.console = console or Console(highlight=False)
        self.live = self.console.is_terminal and not quiet
        self.done = 0
        self._progress: Any = None
        self._task: Any = None
        self.title = title

    def __enter__(self) -> SweepView:
        if self.live:
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

            self._progress = Progress(
                TextColumn("[bold]{task.description}"),
                BarColumn(),
                TextColumn("{task.fields[counts]}"),
                TimeElapsedColumn(),
                TextColumn("{task.fields[running]}"),
                console=self.console,
                refresh_per_second=4,
            )
            self._progress.__enter__()
            self._task = self._progress.add_task(
                self.title, total=max(self.total, 1), counts="", running=""
            )
        elif not self.quiet:
            self.console.print(f"{self.title}: {self.total} case(s) to run")
        return self

    def __exit__(self, *exc: object) -> None:
        if self._progress is not None:
            self._progress.__exit__(None, None, None)

    def finished(self, row: dict[str, Any]) -> None:
        self.done += 1
        if not self.quiet:
            line = case_line(row, self.done, self.total)
            if self._progress is not None:
                self._progress.console.print(line, markup=False)
            else:
                self.console.print(line, markup=False, soft_wrap=True)

    def message(self, text: str) -> None:
        if not self.quiet:
            target = self._progress.console if self._progress is not None else self.console
            target.print(text, markup=False, soft_wrap=True)

    def update(self, rows: list[dict[str, Any]], todo: set[str]) -> None:
        if self._progress is None:
            return
        mine = [r for r in rows if r["case_id"] in todo]
        counts: dict[str, int] = {}
        fraction = 0.0
        running = []
        for r in mine:
            counts[r["status"]] = counts.get(r["status"], 0) + 1
            if r["status"] in ("ok", "failed"):
                fraction += 1
            elif r["status"] == "running":
                fraction += float(r.get("progress") or 0.0)
                running.append(f"{r['case_id'][:24]} {100 * float(r.get('progress') or 0):.0f}%")
        text = "  ".join(f"{k} {v}" for k, v in sorted(counts.items()))
        self._progress.update(
            self._task, completed=fraction, counts=text, running=", ".join(running[:3])
        )
