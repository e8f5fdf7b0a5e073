"""`solidgen demo`: build the showcase models and write each as a mesh file and a picture."""

from __future__ import annotations

from pathlib import Path

from solidgen.cli.commands import parse_imgsize


def write_demo(folder: Path, imgsize: str = "800,600") -> None:
    """Write every showcase model to `folder` as .3mf (colours kept), .stl and .png, plus an index."""
    from rich.console import Console
    from rich.progress import Progress
    from rich.table import Table

    from solidgen.export import save
    from solidgen.io.atomic import atomic_write
    from solidgen.showcase import SHOWCASE

    width, height = parse_imgsize(imgsize)
    folder.mkdir(parents=True, exist_ok=True)
    console = Console(stderr=True)
    rows = []
    with Progress(console=console, transient=True) as progress:
        task = progress.add_task("building models", total=len(SHOWCASE))
        for name, build in SHOWCASE.items():
            progress.update(task, description=f"building {name}")
            node = build()
            solid = node.solid()
            for suffix in (".3mf", ".stl", ".csg"):
                save(node if suffix == ".csg" else solid, folder / f"{name}{suffix}")
            save(solid, folder / f"{name}.png", width=width, height=height, edges=False)
            rows.append((name, build.__doc__.strip().splitlines()[0], solid.n_triangles, solid.volume()))
            progress.advance(task)
    lines = ["# solidgen demo", "", "| model | what | triangles | volume |", "| --- | --- | --- | --- |"]
    lines += [f"| ![{n}]({n}.png) `{n}` | {d} | {t} | {v:.6g} |" for n, d, t, v in rows]
    atomic_write(folder / "README.md", "\n".join(lines) + "\n")
    table = Table(title=f"wrote {len(rows)} models to {folder}/")
    for column in ("model", "triangles", "volume"):
        table.add_column(column)
    for n, _, t, v in rows:
        table.add_row(n, str(t), f"{v:.6g}")
    Console().print(table)
