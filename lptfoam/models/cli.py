"""``lptfoam models``: every sub-model type with its parameters, units and defaults.

Register with ``main.add_command(models)`` (lptfoam.cli). Heavy imports happen inside the
command so ``lptfoam --help`` stays fast.
"""

from __future__ import annotations

import json
from typing import Any

import click


def catalogue_dict(family: str | None = None) -> dict[str, Any]:
    """The catalogue as plain data (what ``--json`` prints)."""
    from lptfoam.foam.versions import VERSIONS, describe, has_type
    from lptfoam.models.registry import EXCLUDED, FAMILIES, REGISTRY

    def versions(family: str, of_type: str) -> str:
        """The OpenFOAM versions that have the type, from their catalogues ("?": none lists
        it, a type defined outside lptfoam)."""
        have = [v for v in VERSIONS if has_type(v, family, of_type)]
        return describe(have) if have else "?"

    out: dict[str, Any] = {"families": [], "excluded": []}
    for name, fam in FAMILIES.items():
        if family is not None and name != family:
            continue
        out["families"].append({
            "family": name, "slot": fam.slot, "scene_key": fam.scene_key, "doc": fam.doc,
            "types": [
                {
                    "type": t, "summary": cls.summary, "solvers": sorted(cls.solvers),
                    "openfoam": versions(name, t),
                    "template": cls.template(),
                    "parameters": [p.__dict__ for p in cls.parameters()],
                }
                for t, cls in REGISTRY[name].items()
            ],
        })  # fmt: skip
    for (fam_name, t), reason in EXCLUDED.items():
        if family is None or fam_name == family:
            out["excluded"].append({"family": fam_name, "type": t, "reason": reason})
    return out


def console_is_tty() -> bool:
    import sys

    return sys.stdout.isatty()


def _fmt(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:g}"
    if isinstance(v, bool):
        return "yes" if v else "no"
    return str(v)


@click.command()
@click.option("--family", "family", default=None, help="Only this family (e.g. forces).")
@click.option("--json", "as_json", is_flag=True, help="Print the catalogue as JSON.")
def models(family: str | None, as_json: bool) -> None:
    """List every OpenFOAM sub-model type lptfoam writes: parameters, units, defaults."""
    from lptfoam.models.registry import FAMILIES

    if family is not None and family not in FAMILIES:
        raise click.BadParameter(
            f"unknown family {family!r} (families: {', '.join(FAMILIES)})", param_hint="--family"
        )
    data = catalogue_dict(family)
    if as_json:
        click.echo(json.dumps(data, indent=2, default=str))
        return
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    console = Console(highlight=False, width=None if console_is_tty() else 140)
    n_types = 0
    for fam in data["families"]:
        console.print(
            f"\n[bold]{fam['family']}[/bold]  {escape(fam['doc'])}\n"
            f"  OpenFOAM: {escape(fam['slot'])}   scene: {escape(fam['scene_key'])}"
        )
        for t in fam["types"]:
            n_types += 1
            solvers = ", ".join(s.replace("icoUncoupledKinematicParcelFoam", "icoUncoupled")
                                for s in t["solvers"])  # fmt: skip
            console.print(
                f"  [cyan]{t['type']}[/cyan]  {escape(t['summary'])}  [dim]({solvers}; "
                f"OpenFOAM {escape(t['openfoam'])})[/dim]"
            )
            if not t["parameters"]:
                continue
            table = Table(show_header=True, header_style="dim", box=None, padding=(0, 1),
                          pad_edge=False)  # fmt: skip
            for col in ("    parameter", "unit", "default", "allowed", "meaning"):
                table.add_column(col, overflow="fold")
            for p in t["parameters"]:
                default = "required" if p["required"] else _fmt(p["default"])
                table.add_row(f"    {p['name']}", escape(p["unit"]), escape(default),
                              escape(p["allowed"]), escape(p["meaning"]))  # fmt: skip
            console.print(table)
    if data["excluded"]:
        console.print("\n[bold]left out[/bold]")
        for e in data["excluded"]:
            console.print(
                f"  [yellow]{escape(e['family'])}.{escape(e['type'])}[/yellow]: "
                f"{escape(e['reason'])}"
            )
    console.print(f"\n{n_types} types in {len(data['families'])} families")
