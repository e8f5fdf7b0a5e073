"""Arguments bound to parameters in the order written, as openscad 2021.01 binds them.

A positional argument takes the next parameter and a named one its name; the later wins, and a
name given after a positional argument took it is "supplied more than once". Every expected
text and tree below is what the openscad 2021.01 binary printed for the same program.
"""

from __future__ import annotations

import pytest

from solidgen.scad.evaluator import evaluate_source


def _run(source: str) -> tuple[list[str], str]:
    result = evaluate_source(source)
    return [line.removesuffix(" in file <string>, line 1") for line in result.log], result.csg()


@pytest.mark.parametrize(("source", "warnings", "tree"), [
    ("cube(1, size=2);", ["WARNING: argument size supplied more than once"],
     "cube(size = [2, 2, 2], center = false);\n"),
    ("cube(size=3, 1);", [], "cube(size = [1, 1, 1], center = false);\n"),
    ("cube(1, true, 3, 4);", ["WARNING: Too many unnamed arguments supplied"],
     "cube(size = [1, 1, 1], center = true);\n"),
    ("cylinder(1, 2, 3, 4, 5, 6);", ["WARNING: Too many unnamed arguments supplied"],
     "cylinder($fn = 0, $fa = 12, $fs = 2, h = 1, r1 = 2, r2 = 3, center = false);\n"),
    ("sphere(1, r=2);", ["WARNING: argument r supplied more than once"],
     "sphere($fn = 0, $fa = 12, $fs = 2, r = 2);\n"),
    ("cylinder(h=1, r=1, h=2);", ["WARNING: argument h supplied more than once"],
     "cylinder($fn = 0, $fa = 12, $fs = 2, h = 2, r1 = 1, r2 = 1, center = false);\n"),
    ("translate([1, 0, 0], v=[2, 0, 0]) cube(1);", ["WARNING: argument v supplied more than once"],
     "multmatrix([[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n"
     "\tcube(size = [1, 1, 1], center = false);\n}\n"),
    ("cube(1, $fn=3, $fn=4);", ["WARNING: argument $fn supplied more than once"],
     "cube(size = [1, 1, 1], center = false);\n"),
])
def test_builtin_module_arguments(source: str, warnings: list[str], tree: str) -> None:
    assert _run(source) == (warnings, tree)


_USER_CALLS = """function f(a, b) = [a, b];
module m(a, b) { echo(m=[a, b]); }
g = function(a, b) [a, b];
"""


@pytest.mark.parametrize(("call", "expected"), [
    ("echo(f(1, a=3));", ["WARNING: argument a supplied more than once", "ECHO: [3, undef]"]),
    ("echo(f(a=1, 2));", ["ECHO: [2, undef]"]),
    ("echo(f(1, 2, b=3));", ["WARNING: argument b supplied more than once", "ECHO: [1, 3]"]),
    ("echo(f(1, 2, 3, a=4));", ["WARNING: Too many unnamed arguments supplied",
                                "WARNING: argument a supplied more than once", "ECHO: [4, 2]"]),
    ("echo(f(1, 2, 3, 4));", ["WARNING: Too many unnamed arguments supplied", "ECHO: [1, 2]"]),
    ("echo(f(1, a=2, a=3));", ["WARNING: argument a supplied more than once"] * 2 + ["ECHO: [3, undef]"]),
    ("echo(f(1, $a=2));", ["ECHO: [1, undef]"]),
    ("echo(f(a=1, a=2, 5));", ["WARNING: argument a supplied more than once", "ECHO: [5, undef]"]),
    ("echo(f(1, b=2, a=3, a=4));", ["WARNING: argument a supplied more than once"] * 2 + ["ECHO: [4, 2]"]),
    ("echo(f(1, c=2, a=3));", ["WARNING: variable c not specified as parameter",
                               "WARNING: argument a supplied more than once", "ECHO: [3, undef]"]),
    ("echo(g(1, a=3));", ["WARNING: argument a supplied more than once", "ECHO: [3, undef]"]),
    ("m(1, b=2, a=5);", ["WARNING: argument a supplied more than once", "ECHO: m = [5, 2]"]),
    ("m(a=1, 7);", ["ECHO: m = [7, undef]"]),
])
def test_user_call_arguments(call: str, expected: list[str]) -> None:
    log, _ = _run(_USER_CALLS + call)
    assert [line.removesuffix(" in file <string>, line 4") for line in log] == expected


def test_calls_in_generated_code_bind_alike() -> None:
    """h runs five times, so its Python code is generated; each call still binds as openscad does."""
    log, _ = _run("function f(a, b) = [a, b];\nfunction h(x) = [f(a=x, 2), f(x, b=x+1), f(x, a=9)];\n"
                  "echo([for (i = [0:4]) h(i)]);\n")
    warning = "WARNING: argument a supplied more than once in file <string>, line 2"
    rows = ", ".join(f"[[2, undef], [{i}, {i + 1}], [9, undef]]" for i in range(5))
    assert log == [warning] * 5 + [f"ECHO: [{rows}]"]
