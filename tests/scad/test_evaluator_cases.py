"""The evaluator against OpenSCAD 2021.01: ECHO/WARNING lines and the .csg dump of small programs.

CASES holds the binary's outputs, recorded once (`openscad -o x.csg case.scad`,
run in the case's folder with $preview true, as -o x.csg runs); the slow test
runs the binary again where it is installed.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from solidgen.scad.evaluator import evaluate_source
from solidgen.scad.runtime_errors import ScadRuntimeError


CASES: dict = {'assign_last_wins': {'source': 'echo(x);\na = 1;\necho(a=a, "s", [1,2.5,"x"], undef);\na = 2;\n',
                      'csg': '',
                      'log': ['WARNING: a was assigned on line 2 but was overwritten in file '
                              'assign_last_wins.scad, line 4',
                              "WARNING: Ignoring unknown variable 'x' in file assign_last_wins.scad, line 1",
                              'ECHO: undef',
                              'ECHO: a = 2, "s", [1, 2.5, "x"], undef']},
 'unknown_names': {'source': 'foo();\necho(bar(1));\necho(y);\n',
                   'csg': '',
                   'log': ["WARNING: Ignoring unknown module 'foo' in file unknown_names.scad, line 1",
                           "WARNING: Ignoring unknown function 'bar' in file unknown_names.scad, line 2",
                           'ECHO: undef',
                           "WARNING: Ignoring unknown variable 'y' in file unknown_names.scad, line 3",
                           'ECHO: undef']},
 'cube_bad_arg': {'source': 'cube("a");\nsphere(d=4);\ncylinder(h=2, d=3, $fn=8);\ncylinder(1,2,3,true);\n',
                  'csg': 'cube(size = [1, 1, 1], center = false);\n'
                         'sphere($fn = 0, $fa = 12, $fs = 2, r = 2);\n'
                         'cylinder($fn = 8, $fa = 12, $fs = 2, h = 2, r1 = 1.5, r2 = 1.5, center = false);\n'
                         'cylinder($fn = 0, $fa = 12, $fs = 2, h = 1, r1 = 2, r2 = 3, center = true);',
                  'log': ['WARNING: Unable to convert cube(size="a", ...) parameter to a number or a vec3 of '
                          'numbers in file cube_bad_arg.scad, line 1']},
 'children': {'source': 'module m() { echo($children, $parent_modules, parent_module(0)); children(); }\n'
                        'm() { cube(); sphere(); }\n',
              'csg': 'group() {\n'
                     '\tgroup() {\n'
                     '\t\tcube(size = [1, 1, 1], center = false);\n'
                     '\t\tsphere($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                     '\t}\n'
                     '}',
              'log': ['ECHO: 2, 1, "m"']},
 'children_index': {'source': 'module m() { children(0); children([0,1]); children(5); echo($children); }\n'
                              'm() { cube(); sphere(); }\n'
                              'translate([1,0,0]) m() { cube(); }\n',
                    'csg': 'group() {\n'
                           '\tcube(size = [1, 1, 1], center = false);\n'
                           '\tgroup() {\n'
                           '\t\tcube(size = [1, 1, 1], center = false);\n'
                           '\t\tsphere($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                           '\t}\n'
                           '}\n'
                           'multmatrix([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                           '\tgroup() {\n'
                           '\t\tcube(size = [1, 1, 1], center = false);\n'
                           '\t\tgroup() {\n'
                           '\t\t\tcube(size = [1, 1, 1], center = false);\n'
                           '\t\t}\n'
                           '\t}\n'
                           '}',
                    'log': ['WARNING: Children index (5) out of bounds (2 children)',
                            'ECHO: 2',
                            'WARNING: Children index (1) out of bounds (1 children)',
                            'WARNING: Children index (5) out of bounds (1 children)',
                            'ECHO: 1']},
 'modifiers': {'source': '#cube();\n'
                         '%sphere();\n'
                         '*cylinder();\n'
                         '%translate([1,0,0]) cube();\n'
                         '#translate([1,0,0]) { cube(); }\n',
               'csg': '#cube(size = [1, 1, 1], center = false);\n'
                      '%sphere($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                      '%multmatrix([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                      '\tcube(size = [1, 1, 1], center = false);\n'
                      '}\n'
                      '#multmatrix([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                      '\tcube(size = [1, 1, 1], center = false);\n'
                      '}',
               'log': []},
 'root_modifier': {'source': 'cube();\n!translate([1,0,0]) sphere();\necho("after");\n',
                   'csg': 'multmatrix([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                          '\tsphere($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                          '}',
                   'log': ['ECHO: "after"']},
 'for_nested': {'source': 'for (i=[0:2], j=[1,2]) translate([i,j,0]) cube();\n'
                          'for (i="ab") echo(i);\n'
                          'for (i=3) echo(i);\n'
                          'for (i=[3:-1:1]) echo(i);\n',
                'csg': 'group() {\n'
                       '\tmultmatrix([[1, 0, 0, 0], [0, 1, 0, 1], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                       '\t\tcube(size = [1, 1, 1], center = false);\n'
                       '\t}\n'
                       '\tmultmatrix([[1, 0, 0, 0], [0, 1, 0, 2], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                       '\t\tcube(size = [1, 1, 1], center = false);\n'
                       '\t}\n'
                       '\tmultmatrix([[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                       '\t\tcube(size = [1, 1, 1], center = false);\n'
                       '\t}\n'
                       '\tmultmatrix([[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                       '\t\tcube(size = [1, 1, 1], center = false);\n'
                       '\t}\n'
                       '\tmultmatrix([[1, 0, 0, 2], [0, 1, 0, 1], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                       '\t\tcube(size = [1, 1, 1], center = false);\n'
                       '\t}\n'
                       '\tmultmatrix([[1, 0, 0, 2], [0, 1, 0, 2], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                       '\t\tcube(size = [1, 1, 1], center = false);\n'
                       '\t}\n'
                       '}\n'
                       'group();\n'
                       'group();\n'
                       'group();',
                'log': ['ECHO: "a"', 'ECHO: "b"', 'ECHO: 3', 'ECHO: 3', 'ECHO: 2', 'ECHO: 1']},
 'intersection_for': {'source': 'intersection_for(i=[0,1]) { cube(i+1); sphere(); }\n',
                      'csg': 'intersection() {\n'
                             '\tcube(size = [1, 1, 1], center = false);\n'
                             '\tsphere($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                             '\tcube(size = [2, 2, 2], center = false);\n'
                             '\tsphere($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                             '}',
                      'log': []},
 'specials': {'source': 'echo($preview, $t, $fn, $fa, $fs);\n'
                        'rotate($fn=5) sphere();\n'
                        'module k() { $fn=7; children(); }\n'
                        'k() sphere();\n',
              'csg': 'multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                     '\tsphere($fn = 5, $fa = 12, $fs = 2, r = 1);\n'
                     '}\n'
                     'group() {\n'
                     '\tgroup() {\n'
                     '\t\tsphere($fn = 7, $fa = 12, $fs = 2, r = 1);\n'
                     '\t}\n'
                     '}',
              'log': ['ECHO: true, 0, 0, 12, 2',
                      'WARNING: Problem converting rotate(a=undef) parameter in file specials.scad, line 2']},
 'modules_args': {'source': 'module m2(a, b=2) { echo(a, b); }\n'
                            'm2(1);\n'
                            'm2(b=5, a=3);\n'
                            'm2(1, 2, 3);\n'
                            'm2(c=1);\n',
                  'csg': 'group();\ngroup();\ngroup();\ngroup();',
                  'log': ['ECHO: 1, 2',
                          'ECHO: 3, 5',
                          'WARNING: Too many unnamed arguments supplied in file modules_args.scad, line 4',
                          'ECHO: 1, 2',
                          'WARNING: variable c not specified as parameter in file modules_args.scad, line 5',
                          'ECHO: undef, 2']},
 'if_let_echo': {'source': 'module e() {}\n'
                           'e();\n'
                           'echo("hi");\n'
                           'if (true) cube();\n'
                           'if (false) cube(); else sphere();\n'
                           'let(a=3) cube(a);\n'
                           'echo("x") cube();\n'
                           'assert(true) cube();\n',
                 'csg': 'group();\n'
                        'group() {\n'
                        '\tcube(size = [1, 1, 1], center = false);\n'
                        '}\n'
                        'group() {\n'
                        '\tsphere($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                        '}\n'
                        'group() {\n'
                        '\tcube(size = [3, 3, 3], center = false);\n'
                        '}\n'
                        'group() {\n'
                        '\tcube(size = [1, 1, 1], center = false);\n'
                        '}\n'
                        'group() {\n'
                        '\tcube(size = [1, 1, 1], center = false);\n'
                        '}',
                 'log': ['ECHO: "hi"', 'ECHO: "x"']},
 'transforms': {'source': 'translate([1,2,3]) {}\n'
                          'color("red") cube();\n'
                          'color([1,0,0], 0.5) cube();\n'
                          'color("#ff000080") cube();\n'
                          'rotate(45) cube();\n'
                          'rotate([10,20,30]) cube();\n'
                          'rotate(a=30, v=[1,1,0]) cube();\n'
                          'scale(2) cube();\n'
                          'mirror([1,0,0]) cube();\n'
                          'multmatrix([[1,0,0,1],[0,1,0,0],[0,0,1,0]]) cube();\n'
                          'translate("a") cube();\n',
                'csg': 'multmatrix([[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]);\n'
                       'color([1, 0, 0, 1]) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'color([1, 0, 0, 0.5]) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'color([1, 0, 0, 0.501961]) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'multmatrix([[0.707107, -0.707107, 0, 0], [0.707107, 0.707107, 0, 0], [0, 0, 1, 0], '
                       '[0, 0, 0, 1]]) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'multmatrix([[0.813798, -0.44097, 0.378522, 0], [0.469846, 0.882564, 0.0180283, 0], '
                       '[-0.34202, 0.163176, 0.925417, 0], [0, 0, 0, 1]]) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'multmatrix([[0.933013, 0.0669873, 0.353553, 0], [0.0669873, 0.933013, -0.353553, 0], '
                       '[-0.353553, 0.353553, 0.866025, 0], [0, 0, 0, 1]]) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'multmatrix([[2, 0, 0, 0], [0, 2, 0, 0], [0, 0, 2, 0], [0, 0, 0, 1]]) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'multmatrix([[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'multmatrix([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}',
                'log': ['WARNING: Unable to convert translate("a") parameter to a vec3 or vec2 of numbers in '
                        'file transforms.scad, line 11']},
 'operations': {'source': 'linear_extrude(height=3, twist=90, scale=2) square(2, center=true);\n'
                          'rotate_extrude(angle=180) translate([2,0]) circle(1);\n'
                          'offset(r=1) square();\n'
                          'offset(delta=1, chamfer=true) square();\n'
                          'projection(cut=true) cube();\n'
                          'hull() { cube(); sphere(); }\n'
                          'minkowski() { cube(); sphere(); }\n'
                          'render(convexity=3) cube();\n'
                          'resize([2,2,2]) cube();\n'
                          'union() { cube(); }\n'
                          'difference() { cube(); sphere(); }\n'
                          'intersection() { cube(); sphere(); }\n'
                          'group() cube();\n',
                'csg': 'linear_extrude(height = 3, center = false, convexity = 1, twist = 90, scale = [2, '
                       '2], $fn = 0, $fa = 12, $fs = 2) {\n'
                       '\tsquare(size = [2, 2], center = true);\n'
                       '}\n'
                       'rotate_extrude(angle = 180, convexity = 2, $fn = 0, $fa = 12, $fs = 2) {\n'
                       '\tmultmatrix([[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n'
                       '\t\tcircle($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                       '\t}\n'
                       '}\n'
                       'offset(r = 1, $fn = 0, $fa = 12, $fs = 2) {\n'
                       '\tsquare(size = [1, 1], center = false);\n'
                       '}\n'
                       'offset(delta = 1, chamfer = true, $fn = 0, $fa = 12, $fs = 2) {\n'
                       '\tsquare(size = [1, 1], center = false);\n'
                       '}\n'
                       'projection(cut = true, convexity = 0) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'hull() {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '\tsphere($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                       '}\n'
                       'minkowski(convexity = 0) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '\tsphere($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                       '}\n'
                       'render(convexity = 3) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'resize(newsize = [2,2,2], auto = [0,0,0], convexity = 0) {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'union() {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}\n'
                       'difference() {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '\tsphere($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                       '}\n'
                       'intersection() {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '\tsphere($fn = 0, $fa = 12, $fs = 2, r = 1);\n'
                       '}\n'
                       'group() {\n'
                       '\tcube(size = [1, 1, 1], center = false);\n'
                       '}',
                'log': []},
 'polys': {'source': 'polyhedron([[0,0,0],[1,0,0],[0,1,0],[0,0,1]], [[0,1,2],[0,3,1],[0,2,3],[1,3,2]]);\n'
                     'polygon([[0,0],[1,0],[0,1]]);\n'
                     'polygon(points=[[0,0],[4,0],[0,4],[1,1],[2,1],[1,2]], paths=[[0,1,2],[3,4,5]]);\n',
           'csg': 'polyhedron(points = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], faces = [[0, 1, 2], [0, '
                  '3, 1], [0, 2, 3], [1, 3, 2]], convexity = 1);\n'
                  'polygon(points = [[0, 0], [1, 0], [0, 1]], paths = undef, convexity = 1);\n'
                  'polygon(points = [[0, 0], [4, 0], [0, 4], [1, 1], [2, 1], [1, 2]], paths = [[0, 1, 2], '
                  '[3, 4, 5]], convexity = 1);',
           'log': []},
 'comprehensions': {'source': 'c = [for (i=[0:3]) if (i%2) i*2, each [7,8]];\n'
                              'echo(c=c, l=let(q=2) q*3, fl=(function(x) x+1)(4));\n'
                              'echo([for (i=[0:2]) let(j=i*i) j], [for (a=0, b=1; a<3; a=a+1, b=b*2) b]);\n',
                    'csg': '',
                    'log': ['ECHO: c = [2, 6, 7, 8], l = 6, fl = 5', 'ECHO: [0, 1, 4], [1, 2, 4]']},
 'hoisting': {'source': 'z = 1;\n'
                        'module scope_test() { echo(z); z = 2; }\n'
                        'scope_test();\n'
                        'function f(n) = n <= 0 ? 0 : n + f(n-1);\n'
                        'echo(f(10));\n'
                        'function g(n, acc=0) = n <= 0 ? acc : g(n-1, acc+n);\n'
                        'echo(g(20000));\n',
              'csg': 'group();',
              'log': ['ECHO: 2', 'ECHO: 55', 'ECHO: 2.0001e+8']},
 'assert_fail': {'source': 'x = 5;\necho("before");\nassert(x < 3, "too big");\n',
                 'csg': '',
                 'log': ['ECHO: "before"',
                         'ERROR: Assertion \'(x < 3)\' failed: "too big" in file assert_fail.scad, line 3']},
 'assert_plain': {'source': 'cube();\nassert(1 > 3);\n',
                  'csg': '',
                  'log': ["ERROR: Assertion '(1 > 3)' failed in file assert_plain.scad, line 2"]},
 'recursion_function': {'source': 'echo(f(0));\nfunction f(n) = f(n+1);\n',
                        'csg': '',
                        'log': ["ERROR: Recursion detected calling function 'f' in file "
                                'recursion_function.scad, line 2']},
 'recursion_module': {'source': 'module r(n) { r(n+1); }\nr(0);\n',
                      'csg': '',
                      'log': ["ERROR: Recursion detected calling module 'r' in file recursion_module.scad, "
                              'line 1']},
 'dynamic_scope': {'source': '$fn = 6;\n'
                             'module a() { sphere(); b(); }\n'
                             'module b() { $fn = 9; circle(); c(); }\n'
                             'module c() { cylinder(); }\n'
                             'a();\n'
                             'echo($fn);\n',
                   'csg': 'group() {\n'
                          '\tsphere($fn = 6, $fa = 12, $fs = 2, r = 1);\n'
                          '\tgroup() {\n'
                          '\t\tcircle($fn = 9, $fa = 12, $fs = 2, r = 1);\n'
                          '\t\tgroup() {\n'
                          '\t\t\tcylinder($fn = 9, $fa = 12, $fs = 2, h = 1, r1 = 1, r2 = 1, center = '
                          'false);\n'
                          '\t\t}\n'
                          '\t}\n'
                          '}',
                   'log': ['ECHO: 6']},
 'ranges_index': {'source': 'v = [10, 20, 30];\n'
                            'echo(v[1], v[5], v.x, v.z, "abc"[1], [1:3], [0:0.5:2]);\n'
                            'for (i = [0:0.5:2]) echo(i);\n',
                  'csg': 'group();',
                  'log': ['ECHO: 20, undef, 10, 30, "b", [1 : 1 : 3], [0 : 0.5 : 2]',
                          'ECHO: 0',
                          'ECHO: 0.5',
                          'ECHO: 1',
                          'ECHO: 1.5',
                          'ECHO: 2']},
 'if_structure': {'csg': 'group();\n'
                          'group();\n'
                          'multmatrix([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]);\n'
                          'group();',
                   'log': ['ECHO: 1'],
                   'source': 'if (false) cube();\n'
                             'if (false) cube(); else {}\n'
                             'module n() { if (false) cube(); }\n'
                             'n();\n'
                             'translate([1,0,0]) if (false) cube();\n'
                             'for (i=[]) cube();\n'
                             'echo(1);\n'}}


def run(name: str, source: str, folder: Path) -> tuple[str, list[str]]:
    """Our csg text and log; a ScadRuntimeError gives an empty dump and its ERROR line last."""
    path = folder / f"{name}.scad"
    path.write_text(source)
    log: list[str] = []
    try:
        result = evaluate_source(source, filename=str(path), preview=True)
    except ScadRuntimeError as error:
        partial = getattr(error, "log", [])
        return "", [*partial, error.openscad_text]
    return result.csg().rstrip("\n"), result.log + log


def expected_log(log: list[str]) -> list[str]:
    return [line for line in log if not line.startswith("TRACE:")]


# cases that take seconds: a tail-recursive loop runs its 1,000,000 iterations before "Recursion detected"
SLOW_CASES = {"recursion_function"}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in SLOW_CASES else n
                                  for n in CASES])
def test_case_matches_openscad(name: str, tmp_path: Path) -> None:
    case = CASES[name]
    csg, log = run(name, case["source"], tmp_path)
    assert log == expected_log(case["log"])
    assert csg == case["csg"]


@pytest.mark.slow
@pytest.mark.parametrize("name", list(CASES))
def test_case_live_against_binary(name: str, tmp_path: Path) -> None:
    if shutil.which("openscad") is None:
        pytest.skip("openscad is not installed")
    source = CASES[name]["source"]
    path = tmp_path / f"{name}.scad"
    path.write_text(source)
    done = subprocess.run(["openscad", "-o", "out.csg", path.name], capture_output=True, text=True,
                          cwd=tmp_path, timeout=60)
    want_log = [line for line in done.stderr.splitlines()
                if line.startswith(("ECHO:", "WARNING:", "DEPRECATED:", "ERROR:"))]
    want_csg = (tmp_path / "out.csg").read_text().rstrip("\n")
    csg, log = run(name, source, tmp_path / "..")
    assert log == want_log
    assert csg == want_csg


def test_range_and_function_comparisons_as_openscad():
    """Recorded from openscad 2021.01: ranges order by begin, step and element count; empty ones are equal."""
    from solidgen.scad.evaluator import evaluate_source

    result = evaluate_source(
        "f=function(x) x; g=function(y) y;\necho(f<g);\n"
        "echo([0:3] > [0:3], [0:3] >= [0:3], [0:2] < [0:3], [1:3] > [0:3], [0:2:4] < [0:3:4], "
        "[1:-1:3] == [-1:-1:1]);\n", filename="cmp.scad")
    assert result.log == [
        "WARNING: operation undefined (function < function) in file cmp.scad, line 2",
        "ECHO: undef",
        "WARNING: begin is smaller than the end, but step is negative in file cmp.scad, line 3",
        "WARNING: begin is smaller than the end, but step is negative in file cmp.scad, line 3",
        "ECHO: false, true, true, true, true, true",
    ]
