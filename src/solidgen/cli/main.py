"""The `solidgen` command: render, info, convert and demo; errors without tracebacks unless --debug."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  pretty_exceptions_enable=False,
                  help="Procedural solid modeling: render, inspect and convert models.")


def _version(value: bool) -> None:
    if value:
        from solidgen import __version__

        typer.echo(f"solidgen {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    debug: Annotated[bool, typer.Option("--debug", help="Show Python tracebacks for errors.")] = False,
    version: Annotated[Optional[bool], typer.Option("--version", callback=_version, is_eager=True,
                                                    help="Print the version and exit.")] = None,
) -> None:
    from solidgen.cli.entry import DEBUG

    DEBUG["on"] = debug


@app.command()
def render(
    model: Annotated[Path, typer.Argument(help="A .py or .scad model, or a mesh file (.stl .obj .off .ply .3mf .glb .amf).")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Output file; its suffix picks the format: "
                                         ".stl .off .obj .3mf .amf .ply .glb (3D), .svg .dxf (2D), .csg (tree), "
                                         ".echo (OpenSCAD's ECHO/WARNING/ERROR text, .scad only), .png")],
    define: Annotated[Optional[list[str]], typer.Option("-D", help="Model parameter name=value (repeatable); for "
                                                        ".scad an OpenSCAD expression, for .py a Python literal.")] = None,
    camera: Annotated[Optional[str], typer.Option(help="OpenSCAD camera: tx,ty,tz,rx,ry,rz,dist or "
                                                  "ex,ey,ez,cx,cy,cz.")] = None,
    imgsize: Annotated[str, typer.Option(help="Picture size W,H.")] = "1024,768",
    edges: Annotated[bool, typer.Option(help="Draw feature edges in pictures.")] = False,
    axes: Annotated[bool, typer.Option(help="Draw the X, Y and Z axes in pictures.")] = False,
    preview: Annotated[bool, typer.Option("--preview", help="Ray-cast the CSG tree to a .png without "
                                          "evaluating booleans (OpenSCAD's F5 preview).")] = False,
    animate: Annotated[Optional[int], typer.Option("--animate", help="Preview N frames at $t = i/N "
                                                   "(.py: param('t')) into a .gif, or numbered .png files.")] = None,
    param_file: Annotated[Optional[Path], typer.Option("-p", help="OpenSCAD customizer parameter file (.json).")] = None,
    param_set: Annotated[Optional[str], typer.Option("-P", help="The parameter set of -p to apply.")] = None,
    hardwarnings: Annotated[bool, typer.Option("--hardwarnings", help="Stop at the first WARNING (.scad).")] = False,
    check_parameters: Annotated[Optional[str], typer.Option("--check-parameters", metavar="true|false",
                                                            help="Accepted for openscad's scripts; solidgen "
                                                            "always warns of unknown arguments (true).")] = None,
    check_parameter_ranges: Annotated[Optional[str], typer.Option("--check-parameter-ranges", metavar="true|false",
                                                                  help="Accepted for openscad's scripts; "
                                                                  "builtins' ranges are not checked.")] = None,
    quiet: Annotated[bool, typer.Option("-q", "--quiet", help="Print only ERROR lines (.scad).")] = False,
    deps_file: Annotated[Optional[Path], typer.Option("-d", help="Write a Makefile rule listing the files the "
                                                      "model read (.scad).")] = None,
    make_command: Annotated[Optional[str], typer.Option("-m", help="Run 'CMD FILE' to make each imported "
                                                        "file that is missing, then render (.scad).")] = None,
    export_format: Annotated[Optional[str], typer.Option("--export-format", help="Output format regardless of "
                                                         "OUTPUT's suffix (stl, binstl, off, ..., echo).")] = None,
    full_render: Annotated[bool, typer.Option("--render", help="A .png of the evaluated geometry (the default "
                                              "unless --preview).")] = False,
    viewall: Annotated[bool, typer.Option("--viewall", help="Fit the whole model in the picture (the default).")] = False,
    autocenter: Annotated[bool, typer.Option("--autocenter", help="Look at the model's centre (the default).")] = False,
    colorscheme: Annotated[Optional[str], typer.Option("--colorscheme", help="Accepted for openscad's scripts; "
                                                       "pictures use solidgen's colours.")] = None,
    projection: Annotated[Optional[str], typer.Option("--projection", metavar="o|p",
                                                      help="o(rtho) or p(erspective) camera for pictures.")] = None,
    view: Annotated[Optional[str], typer.Option("--view", help="openscad's view options, comma separated: axes and "
                                                "edges are drawn; crosshairs, scales, wireframe accepted.")] = None,
) -> None:
    """Evaluate MODEL and write it to OUTPUT (a mesh, a 2D drawing, a .csg tree, .echo text or a PNG).

    Takes openscad's command line too (solidgen render -o out.stl in.scad -D 'x=[1,2]*2').
    """
    from solidgen.cli.commands import render_command

    render_command(model=model, output=output, define=define or [], camera=camera, imgsize=imgsize, edges=edges,
                   axes=axes, preview=preview, animate=animate, param_file=param_file, param_set=param_set,
                   hardwarnings=hardwarnings, check_parameters=check_parameters,
                   check_parameter_ranges=check_parameter_ranges, quiet=quiet, deps_file=deps_file,
                   make_command=make_command, export_format=export_format, full_render=full_render,
                   viewall=viewall, autocenter=autocenter, colorscheme=colorscheme, projection=projection,
                   view=view)


@app.command()
def info(file: Annotated[Path, typer.Argument(help="A model or mesh file.")],
         define: Annotated[Optional[list[str]], typer.Option("-D", help="Model parameter name=value.")] = None) -> None:
    """Print volume, area, bounds, manifold status and triangle count."""
    from solidgen.cli.commands import print_info

    print_info(file, define or [])


@app.command()
def convert(source: Annotated[Path, typer.Argument(help="Input mesh or model file.")],
            target: Annotated[Path, typer.Argument(help="Output file; the suffix picks the format.")]) -> None:
    """Convert between mesh formats (open or messy meshes are kept as they are)."""
    from solidgen.cli.commands import convert_file

    convert_file(source, target)


@app.command()
def demo(folder: Annotated[Path, typer.Argument(help="Where to write the showcase.")] = Path("demo"),
         imgsize: Annotated[str, typer.Option(help="Picture size W,H.")] = "800,600") -> None:
    """Write a small showcase of models and their pictures into FOLDER."""
    from solidgen.cli.demo import write_demo

    write_demo(folder, imgsize)


@app.command()
def animate(
    kind: Annotated[str, typer.Argument(help="boids, life, life3d, particles, growth, clouds, flame, blob or scad.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="out.gif, out.png (numbered frames) or a folder.")],
    source: Annotated[Optional[Path], typer.Argument(help="growth: an .lsys file (a built-in plant if omitted); "
                                                     "scad: the .scad file, evaluated at $t = i/frames.")] = None,
    frames: Annotated[int, typer.Option(help="Number of frames.")] = 60,
    fps: Annotated[float, typer.Option(help="Frames per second.")] = 15.0,
    imgsize: Annotated[Optional[str], typer.Option(help="Picture size W,H.")] = None,
    seed: Annotated[int, typer.Option(help="Random seed (same seed, same animation).")] = 0,
    count: Annotated[Optional[int], typer.Option(help="boids: how many; particles: emitted per second.")] = None,
    dims: Annotated[int, typer.Option(help="boids: 2 or 3 dimensions.")] = 2,
    rule: Annotated[Optional[str], typer.Option(help="life: B/S rule (B3/S23); life3d: S/B/states/M|N (4/4/5/M).")] = None,
    pattern: Annotated[Optional[str], typer.Option(help="life: a pattern name (glider, gosper-gun, ...) or RLE.")] = None,
    steps: Annotated[int, typer.Option(help="Simulation steps (generations) per frame.")] = 1,
    cell: Annotated[int, typer.Option(help="life: pixels per cell.")] = 4,
    edges: Annotated[str, typer.Option(help="life: wrap or fixed.")] = "wrap",
    grid: Annotated[int, typer.Option(help="life3d: cells per side.")] = 32,
    no_obstacle: Annotated[bool, typer.Option("--no-obstacle", help="boids: no obstacle in the middle.")] = False,
    meshes: Annotated[Optional[Path], typer.Option(help="Folder for one mesh file per frame (3D kinds).")] = None,
    mesh_format: Annotated[str, typer.Option(help="Suffix of the per-frame meshes.")] = ".stl",
    points: Annotated[Optional[Path], typer.Option(help="particles: folder for one point-cloud .ply per frame.")] = None,
) -> None:
    """Simulate boids, cellular automata, particles, L-system growth or noise over time; write an animation."""
    from solidgen.cli.animate import animate as run_animation

    run_animation(kind, output, frames=frames, fps=fps, imgsize=imgsize, seed=seed, count=count, dims=dims,
                  rule=rule, pattern=pattern, steps=steps, cell=cell, edges=edges, grid=grid,
                  no_obstacle=no_obstacle, meshes=meshes, mesh_format=mesh_format, source=source, points=points)


@app.command()
def shell(
    preset: Annotated[str, typer.Argument(help="turritella, natica, nautilus, ammonite, conus or epitonium.")] = "turritella",
    output: Annotated[Optional[list[Path]], typer.Option("-o", "--output", help="Output file (repeatable); "
                                                         "the suffix picks a mesh format or .png.")] = None,
    growth: Annotated[Optional[float], typer.Option(help="Spiral growth λ per radian: r = size·e^(λθ).")] = None,
    z0: Annotated[Optional[float], typer.Option(help="Height of the helico-spiral against its radius.")] = None,
    z_growth: Annotated[Optional[float], typer.Option(help="μ for z = z0·e^(μθ) (default λ).")] = None,
    turns: Annotated[Optional[float], typer.Option(help="Whorls from apex to aperture.")] = None,
    a: Annotated[Optional[float], typer.Option(help="Generating curve semi-axis along u (toward the axis).")] = None,
    b: Annotated[Optional[float], typer.Option(help="Generating curve semi-axis along v (along the axis).")] = None,
    center_u: Annotated[Optional[float], typer.Option(help="Generating curve centre offset along u.")] = None,
    center_v: Annotated[Optional[float], typer.Option(help="Generating curve centre offset along v.")] = None,
    tilt: Annotated[Optional[float], typer.Option(help="Generating curve turn in its plane, degrees.")] = None,
    spiral_ribs: Annotated[Optional[int], typer.Option(help="Ribs along the whorls (count round the curve).")] = None,
    spiral_rib_height: Annotated[Optional[float], typer.Option(help="Their relative height.")] = None,
    axial_ribs: Annotated[Optional[int], typer.Option(help="Ribs across the whorls, per turn.")] = None,
    axial_rib_height: Annotated[Optional[float], typer.Option(help="Their relative height.")] = None,
    size: Annotated[Optional[float], typer.Option(help="Aperture spiral radius in model units.")] = None,
    left_handed: Annotated[bool, typer.Option("--left-handed", help="Coil the other way (sinistral).")] = False,
    seed: Annotated[Optional[int], typer.Option(help="Vary the parameters at random from this seed "
                                                "(by ±10% unless --variation says otherwise).")] = None,
    variation: Annotated[float, typer.Option(help="How much to vary each parameter (0.1 = ±10%).")] = 0.0,
    steps: Annotated[int, typer.Option(help="Cross-sections per whorl.")] = 48,
    imgsize: Annotated[str, typer.Option(help="Picture size W,H.")] = "800,800",
    edges: Annotated[bool, typer.Option(help="Draw feature edges in pictures.")] = False,
) -> None:
    """Sweep a seashell (Fowler, Meinhardt & Prusinkiewicz 1992) and write it as meshes or pictures."""
    from solidgen.cli.shell import SHELL_OPTIONS, make_shell

    values = locals()
    parameters = {name: values[name] for name in SHELL_OPTIONS if values[name] is not None}
    make_shell(preset, output or [], parameters=parameters, left_handed=left_handed, seed=seed,
               variation=variation, steps=steps, imgsize=imgsize, edges=edges)


@app.command()
def lsystem(
    source: Annotated[Optional[str], typer.Argument(help="A preset name (see --list) or a .lsys file.")] = None,
    output: Annotated[Optional[Path], typer.Option("-o", "--output", help="Output: .txt (the derived word), "
                                                   ".svg .png (drawing or picture), .stl .obj .glb .3mf .ply .off")] = None,
    n: Annotated[Optional[int], typer.Option("-n", help="Derivation steps (default: the system's).")] = None,
    seed: Annotated[Optional[int], typer.Option(help="Seed for stochastic productions.")] = None,
    dimension: Annotated[Optional[int], typer.Option(help="2 (drawing) or 3 (tubes); default by output.")] = None,
    solid: Annotated[bool, typer.Option("--solid", help="Union the parts into one watertight solid.")] = False,
    sides: Annotated[int, typer.Option(help="Vertices per tube ring.")] = 8,
    imgsize: Annotated[str, typer.Option(help="Picture size W,H.")] = "800,800",
    list_: Annotated[bool, typer.Option("--list", help="List the presets and exit.")] = False,
) -> None:
    """Derive an L-system (a preset or a .lsys file) and write its word, drawing or geometry."""
    from solidgen.cli.lsystem import list_presets, run_lsystem

    if list_:
        typer.echo(list_presets())
        return
    run_lsystem(source, output, n=n, seed=seed, dimension=dimension, solid=solid, sides=sides, imgsize=imgsize)


@app.command()
def terrain(
    output: Annotated[Path, typer.Option("-o", "--output", help="A mesh file (.stl .obj .off .ply .3mf .glb .amf) "
                                         "or a .png picture.")],
    size: Annotated[int, typer.Option(help="Samples per side (2^n + 1 for diamond-square or --adaptive).")] = 257,
    spacing: Annotated[float, typer.Option(help="Distance between samples.")] = 1.0,
    method: Annotated[str, typer.Option(help="noise or diamond-square.")] = "noise",
    input: Annotated[Optional[Path], typer.Option("--input", help="Read heights from a DEM: .asc, .tif or a grey image.")] = None,
    z_scale: Annotated[float, typer.Option(help="Height factor for --input.")] = 1.0,
    feature: Annotated[float, typer.Option(help="Size of the largest noise features.")] = 96.0,
    amplitude: Annotated[float, typer.Option(help="Height of the base octave.")] = 30.0,
    octaves: Annotated[int, typer.Option(help="fBm octaves.")] = 7,
    lacunarity: Annotated[float, typer.Option(help="Frequency factor per octave.")] = 2.0,
    gain: Annotated[float, typer.Option(help="Amplitude factor per octave (2^-H).")] = 0.5,
    kind: Annotated[str, typer.Option(help="fbm, ridged or turbulence.")] = "fbm",
    basis: Annotated[str, typer.Option(help="perlin, value or simplex.")] = "perlin",
    roughness: Annotated[float, typer.Option(help="Diamond-square amplitude factor per level.")] = 0.55,
    thermal: Annotated[int, typer.Option(help="Thermal erosion steps.")] = 0,
    talus: Annotated[float, typer.Option(help="Thermal erosion angle of repose, degrees.")] = 30.0,
    hydraulic: Annotated[int, typer.Option(help="Hydraulic erosion steps.")] = 0,
    water: Annotated[Optional[float], typer.Option(help="Water level: a flat blue surface.")] = None,
    adaptive: Annotated[Optional[float], typer.Option(help="Adaptive quadtree mesh with this vertical error bound.")] = None,
    solid: Annotated[bool, typer.Option("--solid", help="A closed printable solid with a flat base.")] = False,
    base: Annotated[Optional[float], typer.Option(help="Height of the solid's bottom.")] = None,
    top_view: Annotated[bool, typer.Option("--map", help="For .png: a top-down shaded map instead of a 3D view.")] = False,
    imgsize: Annotated[str, typer.Option(help="Picture size W,H.")] = "1024,768",
    seed: Annotated[int, typer.Option(help="Random seed.")] = 0,
) -> None:
    """Make a terrain from noise, diamond-square or a DEM file; erode it; write a mesh, solid or picture."""
    from solidgen.cli.terrain import TerrainOptions, write_terrain

    options = TerrainOptions(size, spacing, method, input, z_scale, feature, amplitude, octaves, lacunarity, gain,
                             kind, basis, roughness, thermal, talus, hydraulic, water, adaptive, solid, base,
                             top_view, imgsize, seed)
    typer.echo(write_terrain(output, options))


@app.command()
def noise(
    output: Annotated[Path, typer.Option("-o", "--output", help="The .png picture or .gif animation to write.")],
    kind: Annotated[str, typer.Option(help="noise, fbm, turbulence, ridged or warp.")] = "fbm",
    basis: Annotated[str, typer.Option(help="perlin, value or simplex.")] = "perlin",
    size: Annotated[str, typer.Option(help="Picture size W,H.")] = "512,512",
    scale: Annotated[float, typer.Option(help="Feature size in pixels.")] = 64.0,
    octaves: Annotated[int, typer.Option(help="Octaves of the fractal sum.")] = 6,
    lacunarity: Annotated[float, typer.Option(help="Frequency factor per octave.")] = 2.0,
    gain: Annotated[float, typer.Option(help="Amplitude factor per octave.")] = 0.5,
    amount: Annotated[float, typer.Option(help="Domain warping strength (--kind warp).")] = 1.0,
    tileable: Annotated[bool, typer.Option("--tileable", help="Make the picture tile seamlessly.")] = False,
    time: Annotated[Optional[float], typer.Option(help="4th noise coordinate, for animation frames.")] = None,
    frames: Annotated[int, typer.Option(help="Frames of a looping .gif animation.")] = 24,
    fps: Annotated[float, typer.Option(help="Frames per second of a .gif.")] = 12.0,
    seed: Annotated[int, typer.Option(help="Random seed.")] = 0,
) -> None:
    """Write a grey picture (.png) or looping animation (.gif) of Perlin, simplex or value noise, fBm, turbulence,
    ridged or warped noise."""
    from solidgen.cli.terrain import write_noise

    typer.echo(write_noise(output, size=size, kind=kind, basis=basis, scale=scale, octaves=octaves,
                           lacunarity=lacunarity, gain=gain, amount=amount, tileable=tileable, time=time,
                           frames=frames, fps=fps, seed=seed))


@app.command()
def fractal(
    kind: Annotated[str, typer.Argument(help="mandelbrot, koch, menger, mandelbulb or diamond-square.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="A .png, .svg/.dxf (koch) or mesh file.")],
    level: Annotated[Optional[int], typer.Option(help="Recursion level (koch, menger, diamond-square).")] = None,
    size: Annotated[str, typer.Option(help="Picture size W,H.")] = "800,600",
    bounds: Annotated[str, typer.Option(help="Mandelbrot: x_min,x_max,y_min,y_max.")] = "-2.5,1.0,-1.3125,1.3125",
    max_iter: Annotated[int, typer.Option(help="Mandelbrot iterations.")] = 256,
    roughness: Annotated[float, typer.Option(help="Diamond-square amplitude factor per level.")] = 0.55,
    resolution: Annotated[int, typer.Option(help="Mandelbulb samples per side.")] = 128,
    height: Annotated[float, typer.Option(help="Koch extrusion height, Menger size, diamond-square amplitude.")] = 30.0,
    seed: Annotated[int, typer.Option(help="Random seed.")] = 0,
) -> None:
    """Write a fractal: a Mandelbrot picture, a Koch snowflake, a Menger sponge, a Mandelbulb or diamond-square."""
    from solidgen.cli.terrain import write_fractal

    typer.echo(write_fractal(kind, output, level=level, size=size, bounds=bounds, max_iter=max_iter,
                             roughness=roughness, resolution=resolution, height=height, seed=seed))


@app.command()
def building(
    rules: Annotated[str, typer.Argument(help="A preset (office, residential, pompeii) or a rule file (.cga).")],
    footprint: Annotated[str, typer.Option(help='Lot: "WxD", "x,y;x,y;..." or a GeoJSON Polygon file.')] = "20x14",
    output: Annotated[Path, typer.Option("-o", "--output", help="Output mesh or .png.")] = Path("building.glb"),
    seed: Annotated[int, typer.Option(help="Seed for stochastic rules.")] = 0,
    param: Annotated[Optional[list[str]], typer.Option("-p", "--param", help="Attribute name=value.")] = None,
    solid: Annotated[bool, typer.Option(help="Union into one watertight solid.")] = False,
) -> None:
    """Derive a building from a shape grammar on a footprint."""
    from solidgen.cli.grammar_cmds import building_command

    typer.echo(building_command(rules, footprint, output, seed=seed, params=param or [], solid=solid))


@app.command()
def city(
    output: Annotated[list[Path], typer.Option("-o", "--output", help="Output(s): .glb .obj .geojson .svg .png.")],
    size: Annotated[float, typer.Option(help="Side of the square site in metres.")] = 2000.0,
    seed: Annotated[int, typer.Option(help="Seed for maps, streets and buildings.")] = 0,
    pattern: Annotated[str, typer.Option(help="Street pattern: grid, radial or organic.")] = "grid",
    segments: Annotated[int, typer.Option(help="Most street segments to grow.")] = 4000,
    detail: Annotated[int, typer.Option(help="Facade detail: 0 light, 1 full.")] = 0,
) -> None:
    """Grow a city (streets, lots, grammar buildings) on a synthetic site with a river."""
    from solidgen.cli.grammar_cmds import city_command

    typer.echo(city_command(output, size=size, seed=seed, pattern=pattern, segments=segments, detail=detail))


@app.command()
def furniture(
    output: Annotated[Path, typer.Option("-o", "--output", help="Output mesh or .png.")] = Path("cabinet.glb"),
    seed: Annotated[int, typer.Option(help="Seed for the derivation.")] = 0,
    width: Annotated[Optional[float], typer.Option(help="Width in mm (random by default).")] = None,
    height: Annotated[Optional[float], typer.Option(help="Height in mm (random by default).")] = None,
    depth: Annotated[float, typer.Option(help="Depth in mm.")] = 400.0,
    fabricate: Annotated[Optional[Path], typer.Option(help="Folder for parts list and cutting SVG/DXF.")] = None,
    parse: Annotated[Optional[Path], typer.Option(help="Parse a boxes-only cabinet mesh instead.")] = None,
) -> None:
    """Derive a cabinet from the furniture grammar (or parse one back) and write boards and cutting sheets."""
    from solidgen.cli.grammar_cmds import furniture_command

    typer.echo(furniture_command(output, seed=seed, width=width, height=height, depth=depth,
                                 fabricate=fabricate, parse=parse))


@app.command()
def sdf(
    model: Annotated[Path, typer.Argument(help="A .py file that sets `model = <an SDF>` (solidgen.volume.sdf).")],
    output: Annotated[Path, typer.Option("-o", "--output", help="A mesh (.stl .obj ...), a .png picture or "
                                         "a voxel grid (.npy .npz .nrrd .vtk).")],
    resolution: Annotated[int, typer.Option(help="Samples along the longest side of the bounds.")] = 128,
    step: Annotated[Optional[float], typer.Option(help="Sample spacing (overrides --resolution).")] = None,
    define: Annotated[Optional[list[str]], typer.Option("-D", help="Model parameter name=value (repeatable).")] = None,
    imgsize: Annotated[str, typer.Option(help="Picture size W,H for .png output.")] = "1024,768",
) -> None:
    """Mesh a signed distance field model with marching cubes and write it."""
    from solidgen.cli.volume_fields import sdf_to_file

    typer.echo(sdf_to_file(model, output, define or [], resolution=resolution, step=step, imgsize=imgsize))


@app.command(name="slice")
def slice_volume(
    source: Annotated[Path, typer.Argument(help="A voxel grid (.npy .npz .nrrd .vtk), an SDF model (.py) or a mesh.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="A folder (--mode slices) or a .png file.")],
    mode: Annotated[str, typer.Option(help="slices (a PNG per slice), montage or xray.")] = "slices",
    axis: Annotated[str, typer.Option(help="Slice normal or X-ray direction: x, y or z.")] = "z",
    step: Annotated[int, typer.Option(help="Every step-th slice (--mode slices).")] = 1,
    count: Annotated[int, typer.Option(help="Slices in a montage.")] = 16,
    pixel: Annotated[int, typer.Option(help="Pixels per voxel.")] = 1,
    resolution: Annotated[int, typer.Option(help="Voxels along the longest side for .py and mesh input.")] = 64,
    colormap: Annotated[str, typer.Option(help="gray or signed (for distance grids).")] = "gray",
    define: Annotated[Optional[list[str]], typer.Option("-D", help="Model parameter name=value (repeatable).")] = None,
) -> None:
    """Write slice images, a montage or an X-ray picture of a volume."""
    from solidgen.cli.volume_fields import slice_to_images

    typer.echo(slice_to_images(source, output, define or [], axis=axis, step=step, mode=mode, count=count,
                               pixel=pixel, resolution=resolution, colormap=colormap))


@app.command()
def voxelize(
    mesh: Annotated[Path, typer.Argument(help="A mesh file (may be open or messy) or a .py/.scad model.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Grid (.npy .npz .nrrd .vtk) or its surface "
                                         "(.stl .obj .off .ply .3mf .glb .amf).")],
    resolution: Annotated[int, typer.Option(help="Voxels along the longest side.")] = 128,
    method: Annotated[str, typer.Option(help="winding (robust), parity or rays.")] = "winding",
    mode: Annotated[str, typer.Option(help="center (centre inside) or conservative (partially inside).")] = "center",
) -> None:
    """Voxelize MESH into an occupancy grid."""
    from solidgen.cli.volume_tools import voxelize_file

    voxelize_file(mesh, output, resolution=resolution, method=method, mode=mode)


@app.command()
def repair(
    mesh: Annotated[Path, typer.Argument(help="A messy mesh: holes, overlaps, flipped or duplicated faces.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="The closed manifold (.stl .obj .off .ply .3mf .glb .amf).")],
    resolution: Annotated[int, typer.Option(help="Voxels along the longest side.")] = 128,
    sharp: Annotated[bool, typer.Option(help="Keep sharp edges: boundary of the inside tets of an fTetWild "
                                        "mesh instead of marching cubes (slower).")] = False,
    orient: Annotated[bool, typer.Option(help="Turn stray flipped faces back first.")] = True,
) -> None:
    """Repair MESH into a closed manifold solid by generalized winding numbers."""
    from solidgen.cli.volume_tools import repair_file

    repair_file(mesh, output, resolution=resolution, sharp=sharp, orient=orient)


@app.command()
def tetra(
    model: Annotated[Path, typer.Argument(help="A closed mesh or a .py/.scad model.")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Tets (.vtk .mesh .npz) or their boundary (a mesh suffix).")],
    engine: Annotated[str, typer.Option(help="ftetwild (MPL-2.0) or tetgen (AGPL-3.0 extra).")] = "ftetwild",
    max_volume: Annotated[Optional[float], typer.Option(help="Largest tet volume.")] = None,
    radius_edge_ratio: Annotated[Optional[float], typer.Option(help="Largest radius-edge ratio (tetgen).")] = None,
    min_dihedral: Annotated[Optional[float], typer.Option(help="Smallest dihedral angle, degrees (tetgen).")] = None,
    preserve_boundary: Annotated[bool, typer.Option(help="Keep the input triangles (tetgen).")] = False,
    edge_length: Annotated[Optional[float], typer.Option(help="Target edge length / bbox diagonal (ftetwild).")] = None,
) -> None:
    """Fill MODEL with tetrahedra."""
    from solidgen.cli.volume_tools import tetra_file

    tetra_file(model, output, engine=engine, max_volume=max_volume, radius_edge_ratio=radius_edge_ratio,
               min_dihedral=min_dihedral, preserve_boundary=preserve_boundary, edge_length=edge_length)


def main() -> None:
    """Entry point (also `python -m solidgen.cli.main`): see solidgen.cli.entry."""
    from solidgen.cli.entry import main as entry_main

    entry_main()


if __name__ == "__main__":
    main()
