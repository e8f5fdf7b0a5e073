"""A child of the other dimension is left out with openscad 2021.01's two lines, at the child's
place (recorded from the binary): the module call, `if` or builtin that made it."""

from __future__ import annotations

from pathlib import Path

from solidgen.io import load

MIXED = """\
union() {
  cube(1);
  square(2);
}
translate([3,0,0]) difference() { square(3); cube(1); }
module flat() square(1);
module two() { cube(2); flat(); }
two();
two();
if (true) { cube(1); circle(1); }
intersection() { sphere(1); # square(1); }
"""


def _left_out(child: int, operation: int, line: int) -> str:
    place = f" in file mix.scad, line {line}"
    return (f"WARNING: Mixing 2D and 3D objects is not supported{place}\n"
            f"WARNING: Ignoring {child}D child object for {operation}D operation{place}\n")


MIXED_ERR = "".join(_left_out(*case) for case in
                    [(2, 3, 3), (3, 2, 5), (2, 3, 7), (2, 3, 7), (2, 3, 10), (2, 3, 11), (2, 3, 5)])


def test_children_of_the_other_dimension_are_named_where_they_were_made(tmp_path: Path, render_cli) -> None:
    (tmp_path / "mix.scad").write_text(MIXED)
    code, err = render_cli(["-o", "mix.stl", "mix.scad"], tmp_path)
    assert code == 0 and err == MIXED_ERR
    # left: the union's cube, two()'s cubes (one place), the if's cube, the sphere's lens (all but the 2D ones)
    solid = load(tmp_path / "mix.stl").merged()
    assert solid.is_watertight() and abs(solid.volume() - 8.0) < 1e-9


def test_a_tree_from_scad_pickles_with_its_places(tmp_path: Path) -> None:
    """Where a node was made is kept outside its value, picklable: a tree crosses processes as before."""
    import pickle

    from solidgen.scad.evaluator import evaluate_source

    model = tmp_path / "mix.scad"
    nodes = evaluate_source(MIXED, filename=str(model)).nodes
    again = pickle.loads(pickle.dumps(nodes))
    assert again == nodes
    assert [node.made_at() for node in again] == [f" in file mix.scad, line {n}" for n in (1, 5, 8, 9, 10, 11)]
