"""The module name stack behind parent_module() and $parent_modules, as openscad 2021.01 keeps it
(every expected text below is what the binary printed for the same file): user modules only, not
builtin modules, `for` or children(); a module is on it from before its arguments are evaluated;
$parent_modules is its size, unknown at the top level; parent_module() of a non-number is undef,
silently. From the command line no view is set: $vpr is [0, 0, 0] and $vpd 500."""

from __future__ import annotations

import pytest

CASES = {
    'builtins': (
        'module a() { echo(parent_module(0), parent_module(1), parent_module(2), $parent_modules); children(); }\n'
        'module b() a() echo("inner", parent_module(0), $parent_modules);\n'
        'b();\n'
        'echo(parent_module(0), $parent_modules, parent_module(-1), parent_module("x"));\n'
        'translate([1,0,0]) a();\n'
        'for (i = [0:0]) a();\n'
        'function f() = parent_module(0);\n'
        'module c() echo(f());\n'
        'c();\n'
        'echo($vpr, $vpt, $vpd, $vpf, $preview, $t, $fn, $fa, $fs);\n'
        'module d() echo($children, children(5), children(-1));\n'
        'd() { cube(); sphere(); }\n',
        'WARNING: Parent module index (2) greater than the number of modules on the stack in file '
        'builtins.scad, line 1\n'
        'ECHO: "a", "b", undef, 2\n'
        'ECHO: "inner", "a", 2\n'
        'WARNING: Parent module index (0) greater than the number of modules on the stack in file '
        'builtins.scad, line 4\n'
        "WARNING: Ignoring unknown variable '$parent_modules' in file builtins.scad, line 4\n"
        'WARNING: Negative parent module index (-1) not allowed in file builtins.scad, line 4\n'
        'ECHO: undef, undef, undef, undef\n'
        'WARNING: Parent module index (1) greater than the number of modules on the stack in file '
        'builtins.scad, line 1\n'
        'WARNING: Parent module index (2) greater than the number of modules on the stack in file '
        'builtins.scad, line 1\n'
        'ECHO: "a", undef, undef, 1\n'
        'WARNING: Parent module index (1) greater than the number of modules on the stack in file '
        'builtins.scad, line 1\n'
        'WARNING: Parent module index (2) greater than the number of modules on the stack in file '
        'builtins.scad, line 1\n'
        'ECHO: "a", undef, undef, 1\n'
        'ECHO: "c"\n'
        'ECHO: [0, 0, 0], [0, 0, 0], 500, 22.5, true, 0, 0, 12, 2\n'
        "WARNING: Ignoring unknown function 'children' in file builtins.scad, line 11\n"
        "WARNING: Ignoring unknown function 'children' in file builtins.scad, line 11\n"
        'ECHO: 2, undef, undef\n'),
    'children': (
        'module m() translate([0,0,0]) echo(parent_module(0), $parent_modules);\n'
        'm();\n'
        'module n() { echo(parent_module(0), $parent_modules); }\n'
        'translate([0,0,0]) n();\n'
        'union() n();\n'
        'color("red") for (i = [0]) n();\n'
        'module p() children();\n'
        'p() n();\n'
        'p() echo(parent_module(0), $parent_modules);\n'
        'echo($parent_modules);\n',
        'ECHO: "m", 1\n'
        'ECHO: "n", 1\n'
        'ECHO: "n", 1\n'
        'ECHO: "n", 1\n'
        'ECHO: "n", 2\n'
        'ECHO: "p", 1\n'
        "WARNING: Ignoring unknown variable '$parent_modules' in file children.scad, line 10\n"
        'ECHO: undef\n'),
    'arguments': (
        'module m(x, y) echo(x, y, parent_module(0), $parent_modules);\n'
        'module q() m(parent_module(0), $parent_modules);\n'
        'q();\n'
        'm(1, 2);\n'
        'function f() = [parent_module(0), $parent_modules];\n'
        'module r() echo(f());\n'
        'r();\n'
        'module s() { x = $parent_modules; echo(x); children(); }\n'
        's() s();\n',
        'ECHO: "m", 2, "m", 2\n'
        'ECHO: 1, 2, "m", 1\n'
        'ECHO: ["r", 1]\n'
        'ECHO: 1\n'
        'ECHO: 2\n'),
}


@pytest.mark.parametrize("codegen", ["closures", "generated"])
@pytest.mark.parametrize("name", sorted(CASES))
def test_the_module_stack_as_openscad_keeps_it(echo_text, name: str, codegen: str) -> None:
    source, expected = CASES[name]
    assert echo_text(name, source, codegen) == expected
