"""``lptfoam sweep run|status|collect|export|report`` (a click group for the main CLI).

Exit codes as in the main CLI: 0 success, 1 some case failed, 2 bad input (nothing written),
3 the sweep is already being run by another process, 130 interrupted.
"""

from __future__ import annotations

import json
import sys
import tomllib
from pathlib import Path
from typing import Any

import click

from lptfoam.entry import HandledGroup

EXIT_FAILED, EXIT_BAD_INPUT, EXIT_BUSY, EXIT_INTERRUPTED = 1, 2, 3, 130


def _sweep_dir(target: str) -> Any:
    """A sweep folder, or the sweep file (then its default folder runs/NAME)."""
    from lptfoam.sweep.sweepdir import SweepDir

    p = Path(target)
    if p.is_file() and p.suffix == ".toml":
        try:
            name = tomllib.loads(p.read_text()).get("name")
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
            raise click.ClickException(f"{target}: {exc}") from None
        p = Path("runs") / str(name)
    sd = SweepDir(p)
    if not sd.exists() and not sd.store_path.exists() and not sd.cases_dir.is_dir():
        click.echo(
            f"{target}: not a sweep folder (no sweep.json); run `lptfoam sweep run "
            "SWEEP_FILE -o DIR` first",
            err=True,
        )
        sys.exit(EXIT_BAD_INPUT)
    return sd


def _console() -> Any:
    from rich.console import Console

    return Console(highlight=False)


@click.group(cls=HandledGroup, context_settings={"help_option_names": ["-h", "--help"]})
def sweep() -> None:
    """Parameter sweeps: many cases from one sweep file, run locally or on Slurm."""


@sweep.command()
@click.argument("sweep_file", type=click.Path(exists=True, dir_okay=False))
@click.option(
    "-o",
    "--output",
    "out",
    type=click.Path(file_okay=False),
    help="Sweep folder [default: runs/NAME].",
)
@click.option(
    "--backend", type=click.Choice(["local", "slurm"]), default="local", show_default=True
)
@click.option(
    "-j",
    "--cores",
    type=click.IntRange(1, 4096),
    default=None,
    help="Local: cores to use [default: all]; a case takes n_procs of them.",
)
@click.option("--retry-failed", is_flag=True, help="Run failed cases again too.")
@click.option(
    "--dry-run",
    is_flag=True,
    help="Check everything and show what would run (Slurm: print the sbatch script).",
)
@click.option(
    "--throttle",
    type=click.IntRange(1, 100000),
    default=None,
    help="Slurm: at most this many array tasks at once (%N).",
)
@click.option("--no-wait", is_flag=True, help="Slurm: submit and return (see `sweep status`).")
@click.option(
    "--poll",
    type=float,
    default=2.0,
    show_default=True,
    help="Slurm: seconds between squeue polls.",
)
@click.option(
    "--generate-only",
    is_flag=True,
    help="Write every case folder (in parallel, -j) to inspect them; run nothing.",
)
@click.option("-q", "--quiet", is_flag=True, help="No progress view.")
def run(
    sweep_file: str,
    out: str | None,
    backend: str,
    cores: int | None,
    retry_failed: bool,
    dry_run: bool,
    throttle: int | None,
    no_wait: bool,
    poll: float,
    generate_only: bool,
    quiet: bool,
) -> None:
    """Run (or resume) the sweep SWEEP_FILE: finished cases are skipped, interrupted ones rerun.

    Every case is checked (its scene built and validated) before any case is written.
    """
    from lptfoam.sweep.backends import Backend, LocalBackend, SlurmBackend, SlurmError
    from lptfoam.sweep.orchestrate import prepare, preview, run_sweep
    from lptfoam.sweep.spec import SweepError
    from lptfoam.sweep.sweepdir import SweepBusy
    from lptfoam.sweep.view import SweepView

    try:
        sw, sd = prepare(sweep_file, out)
    except SweepError as err:
        click.echo(str(err), err=True)
        sys.exit(EXIT_BAD_INPUT)
    cases = sd.cases()
    console = _console()
    if generate_only:
        sys.exit(_generate(sd, cases, cores, console))
    if backend == "local":
        chosen: Backend = LocalBackend(sd, cores=cores)
        title = f"sweep {sw.name}"
    else:
        chosen = SlurmBackend(sd, sw.name, sw.slurm, throttle=throttle, poll=poll, wait=not no_wait)
        title = f"sweep {sw.name} (Slurm)"
    view = SweepView(title, len(cases), quiet=quiet, console=console)
    try:
        if dry_run:
            click.echo(preview(sd, cases, chosen, retry_failed=retry_failed))
            sys.exit(0)
        counts = run_sweep(sd, cases, chosen, view, retry_failed=retry_failed)
    except SweepBusy as exc:
        click.echo(str(exc), err=True)
        sys.exit(EXIT_BUSY)
    except SlurmError as exc:
        click.echo(str(exc), err=True)
        sys.exit(EXIT_FAILED)
    except ValueError as exc:  # cases this backend cannot run (n_procs above --cores)
        click.echo(str(exc), err=True)
        sys.exit(EXIT_BAD_INPUT)
    except KeyboardInterrupt:
        click.echo("interrupted; run the same command again to resume", err=True)
        sys.exit(EXIT_INTERRUPTED)
    if backend == "slurm" and no_wait:
        sys.exit(0)
    sys.exit(_summary(console, sd, counts))


def _generate(sd: Any, cases: list[Any], cores: int | None, console: Any) -> int:
    import os

    from lptfoam.sweep.orchestrate import generate

    res = generate(sd, cases, workers=cores or os.cpu_count() or 1)
    console.print(
        f"{sd.cases_dir}: wrote {res['written']} case folder(s), "
        f"{res['skipped']} already there or done",
        soft_wrap=True,
        markup=False,
    )
    for cid, why in res["failed"]:
        console.print(f"  FAILED {cid}: {why}", markup=False, soft_wrap=True)
    return EXIT_FAILED if res["failed"] else 0


def _summary(console: Any, sd: Any, counts: dict[str, int]) -> int:
    text = ", ".join(f"{k} {v}" for k, v in counts.items() if v)
    console.print(f"sweep {sd.root}: {text}", soft_wrap=True, markup=False)
    console.print(
        f"  results: lptfoam sweep report {sd.root}  |  lptfoam sweep export {sd.root}",
        soft_wrap=True,
        markup=False,
    )
    return EXIT_FAILED if counts.get("failed") else 0


@sweep.command()
@click.argument("target", type=click.Path(exists=True))
@click.option("--json", "as_json", is_flag=True, help="Print the rows as JSON.")
def status(target: str, as_json: bool) -> None:
    """Counts, running and failed cases of a sweep (Slurm jobs are polled)."""
    from lptfoam.sweep.backends.slurm import shell_notice
    from lptfoam.sweep.orchestrate import refresh
    from lptfoam.sweep.sweepdir import collect, read_json
    from lptfoam.sweep.view import one_line

    sd = _sweep_dir(target)
    with sd.store() as store:
        collect(sd, store)
        refresh(sd, store)
        rows = store.rows()
        counts = store.counts()
        jobs = store.jobs()
    slurm = ((read_json(sd.manifest_path) or {}).get("spec") or {}).get("slurm") or {}
    setup = [str(x) for x in slurm.get("setup") or []]
    if as_json:
        out = {"counts": counts, "rows": rows, "slurm_setup": setup}
        click.echo(json.dumps(out, indent=2, default=str))
        return
    console = _console()
    console.print(
        f"sweep {sd.root}: {len(rows)} case(s): "
        + ", ".join(f"{k} {v}" for k, v in counts.items() if v),
        markup=False,
    )
    for line in shell_notice(setup, slurm.get("python")):
        console.print(line, markup=False, soft_wrap=True)
    for j in jobs:
        console.print(
            f"  Slurm job {j['job_id']}: {len(j['cases'])} task(s) ({j['script']})", markup=False
        )
    for r in rows:
        if r["status"] == "running":
            console.print(
                f"  running  {r['case_id']} {100 * float(r.get('progress') or 0):.0f}% "
                f"({r.get('backend')} {r.get('job_id') or r.get('pid') or ''})",
                markup=False,
            )
    for r in rows:
        if r["status"] == "failed":
            console.print(
                f"  FAILED   {r['case_id']}: {r.get('kind')}: {one_line(r.get('message'))}",
                markup=False,
                soft_wrap=True,
            )
    for r in rows:
        if r["status"] == "pending" and r.get("kind") == "interrupted":
            console.print(
                f"  interrupted {r['case_id']}: {one_line(r.get('message'))}",
                markup=False,
                soft_wrap=True,
            )


@sweep.command()
@click.argument("target", type=click.Path(exists=True))
def collect(target: str) -> None:
    """Ingest every case folder's status.json into the store (rebuilds a lost store)."""
    from lptfoam.sweep.orchestrate import refresh
    from lptfoam.sweep.sweepdir import collect as do_collect

    sd = _sweep_dir(target)
    with sd.store() as store:
        res = do_collect(sd, store)
        refresh(sd, store)
        counts = store.counts()
    click.echo(
        f"{sd.root}: read {res['read']} status file(s), {res['changed']} changed the "
        "store; " + ", ".join(f"{k} {v}" for k, v in counts.items() if v)
    )


def _analysed(sd: Any, tolerance: float | None) -> tuple[dict[str, Any], dict[str, Any], Any]:
    from lptfoam.sweep.analysis import analyse
    from lptfoam.sweep.sweepdir import collect as do_collect

    manifest = sd.manifest()
    with sd.store() as store:
        do_collect(sd, store)
        rows = store.rows()
        counts = store.counts()
    return manifest["spec"], analyse(manifest["spec"], rows, tolerance), counts


@sweep.command()
@click.argument("target", type=click.Path(exists=True))
@click.option(
    "-o",
    "--output",
    "out",
    type=click.Path(dir_okay=False),
    help="CSV file ('-' for stdout) [default: DIR/results.csv].",
)
def export(target: str, out: str | None) -> None:
    """Write every case (parameters, status, metrics, error, times) as CSV."""
    import io

    from lptfoam.sweep.table import write_csv

    sd = _sweep_dir(target)
    spec, a, _ = _analysed(sd, None)
    if out == "-":
        buf = io.StringIO()
        write_csv(spec, a["rows"], buf)
        click.echo(buf.getvalue(), nl=False)
        return
    path = Path(out) if out else sd.root / "results.csv"
    write_csv(spec, a["rows"], path)
    click.echo(f"wrote {path} ({len(a['rows'])} case(s))")


@sweep.command()
@click.argument("target", type=click.Path(exists=True))
@click.option(
    "--tolerance",
    type=float,
    default=None,
    help="Error tolerance [default: the sweep file's reference.tolerance].",
)
@click.option(
    "-o",
    "--output",
    "out",
    type=click.Path(dir_okay=False),
    help="HTML file [default: DIR/report.html].",
)
def report(target: str, tolerance: float | None, out: str | None) -> None:
    """Error against cost for every case, the Pareto front, the cheapest setting in tolerance."""
    from lptfoam.sweep.cases import short
    from lptfoam.sweep.report import render_report
    from lptfoam.sweep.table import columns

    sd = _sweep_dir(target)
    spec, a, counts = _analysed(sd, tolerance)
    path = Path(out) if out else sd.root / "report.html"
    path.write_text(render_report(spec, a, counts))
    console = _console()
    params = list(spec.get("axes", {})) or columns(spec, a["rows"])[0]

    def label(r: dict[str, Any]) -> str:
        return ", ".join(f"{p}={short(r['params'].get(p))}" for p in params)

    console.print(f"sweep {spec['name']}: " + ", ".join(f"{k} {v}" for k, v in counts.items() if v))
    if spec.get("reference"):
        for r in a["front"]:
            console.print(
                f"  front: {label(r)}: error {r['error']:.3g}, cost {r['cost']:.3g} s", markup=False
            )
        ch = a.get("cheapest")
        if ch is not None:
            console.print(
                f"  cheapest within tolerance {a['tolerance']:g}: {label(ch)} "
                f"(error {ch['error']:.3g}, cost {ch['cost']:.3g} s)",
                markup=False,
            )
        for n in a["notes"]:
            console.print(f"  note: {n}", markup=False)
    console.print(f"report: {path}")


def main() -> None:  # ``python -m lptfoam.sweep.cli`` without the main CLI
    sweep()


if __name__ == "__main__":
    main()
