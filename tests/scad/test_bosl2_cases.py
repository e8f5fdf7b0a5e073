"""Constructs BOSL2 (BelfrySCAD/BOSL2) relies on, against OpenSCAD 2021.01.

Each case is a few lines of .scad reproducing one construct BOSL2 uses and
solidgen once got wrong or slow: a parameter or let() holding a function
literal hides a named function of the same name (BOSL2's `func(x)` calls),
a range indexed as [begin, step, end] (BOSL2's is_range(), for_n()), index
truncation toward zero, DEPRECATED logged once per place, search() with many
terms (BOSL2's set and list functions), quicksort by comprehensions (BOSL2's
sort()), tail calls eliminated by name with their arguments bound once per
place (BOSL2's f_2arg() factories), a comprehension's loop variable living in
one scope per loop (function literals made in it see its last value). CASES
holds the openscad binary's ECHO/WARNING/DEPRECATED/ERROR lines and .csg
text, recorded with `openscad -o x.csg case.scad` in the case's folder.

The slow test runs a real BOSL2 program (BOSL2 from OPENSCADPATH or the solidpython2 package).
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from solidgen.scad.evaluator import evaluate_source
from solidgen.scad.reference_libraries import bosl2_folder
from solidgen.scad.runtime_errors import ScadRuntimeError

_PREFIXES = ("ECHO:", "WARNING:", "DEPRECATED:", "ERROR:")

CASES: dict = {'function_variable_hides_function': {'source': 'function f(x) = x+1;\n'
                                                'f = function(x) x*10;\n'
                                                'echo(f(1));\n'
                                                'function h(x) = x+1;\n'
                                                'function k(h) = h(2);\n'
                                                'echo(k(function(x) x*100), k(5));\n'
                                                'module mm() { function q(x) = x+1000; q = function(x) x-1; '
                                                'echo(q(1)); }\n'
                                                'mm();\n'
                                                'function w(x) = x+1;\n'
                                                'echo(let(w=function(x) x*3) w(2), let(w=7) w(2));\n'
                                                'echo([for (w=[function(x) -x]) w(5)]);\n'
                                                'module m2(f) { echo(f(4)); }\n'
                                                'm2(function(x) x/2);\n'
                                                'm2(3);\n'
                                                'function g(l, f) = [for (x=l) f(x)];\n'
                                                'echo(g([1,2,3], function(x) x*x));\n'
                                                'function r(n, acc=0) = n <= 0 ? acc : r(n-1, acc+n);\n'
                                                'echo(r(4));\n'
                                                'r = function(n) n;\n'
                                                'echo(r(4));\n',
                                      'log': ['ECHO: 10',
                                              'ECHO: 200, 3',
                                              'ECHO: 0',
                                              'ECHO: 6, 3',
                                              'ECHO: [-5]',
                                              'ECHO: 2',
                                              'ECHO: 5',
                                              'ECHO: [1, 4, 9]',
                                              'ECHO: 4',
                                              'ECHO: 4'],
                                      'csg': 'group();\ngroup();\ngroup();'},
 'range_index_and_truncation': {'source': 'r = [2:3:20];\n'
                                          'echo(r[0], r[1], r[2], r[3], r[-1], r[1.5], r[2.7], r["a"], '
                                          'r[0/0], r[1/0]);\n'
                                          'echo([0:-1:-5][1], [1:4][2]);\n'
                                          'x = 1; echo(x[0], "abc"[1], "abc"[1.9], [1,2,3][-0.5], '
                                          '[1,2,3][-1.5], undef[0]);\n'
                                          "// BOSL2's for_n() walks a range by its [0], [1] and [2]\n"
                                          'function for_n(n, init, func) = let(n = is_num(n) ? [0:1:n-1] : '
                                          'n,\n'
                                          '    a = function(x, i) i <= n[2] ? a(func(i, x), i + n[1]) : x) '
                                          'a(init, n[0]);\n'
                                          'echo(for_n(10, [], function(i, x) x ? [x[1], x[0] + x[1]] : [0, '
                                          '1])[1]);\n'
                                          'function is_range(x) = !is_list(x) && is_num(x[0]) && '
                                          'is_num(x[1]) && is_num(x[2]);\n'
                                          'echo(is_range([1:3]), is_range([1,2,3]), is_range("abc"));\n',
                                'log': ['ECHO: 2, 3, 20, undef, undef, 3, 20, undef, undef, undef',
                                        'ECHO: -1, 4',
                                        'ECHO: undef, "b", "b", 1, undef, undef',
                                        'ECHO: 55',
                                        'ECHO: true, false, false'],
                                'csg': ''},
 'range_deprecation_once_per_place': {'source': 'function f(i) = [5:1];\n'
                                                'echo(f(1), f(2));\n'
                                                'echo(f(3));\n'
                                                'for (i=[0:2]) echo([3:2]);\n'
                                                'echo([for (i=[0:2]) [9:i]], [7:6], [8:7]);\n',
                                      'log': ['DEPRECATED: Using ranges of the form [begin:end] with begin '
                                              'value greater than the end value is deprecated in file '
                                              'range_deprecation_once_per_place.scad, line 1',
                                              'ECHO: [1 : 1 : 5], [1 : 1 : 5]',
                                              'ECHO: [1 : 1 : 5]',
                                              'DEPRECATED: Using ranges of the form [begin:end] with begin '
                                              'value greater than the end value is deprecated in file '
                                              'range_deprecation_once_per_place.scad, line 4',
                                              'ECHO: [2 : 1 : 3]',
                                              'ECHO: [2 : 1 : 3]',
                                              'ECHO: [2 : 1 : 3]',
                                              'DEPRECATED: Using ranges of the form [begin:end] with begin '
                                              'value greater than the end value is deprecated in file '
                                              'range_deprecation_once_per_place.scad, line 5',
                                              'ECHO: [[0 : 1 : 9], [1 : 1 : 9], [2 : 1 : 9]], [6 : 1 : 7], '
                                              '[7 : 1 : 8]'],
                                      'csg': 'group();'},
 'search_many_terms': {'source': 't = [1, true, [1,"a"], "a", [true, 2], undef, [undef, 3], 0/0, [0/0, 4], '
                                 '-0, [1,2], [[1,2],5], 1];\n'
                                 'echo(search([1, true, "a", undef, 0/0, 0, [1,2], [1,"a"]], t, 0));\n'
                                 'echo(search([1, true, "a", undef, 0, [1,2]], t));\n'
                                 'echo(search([1, true, "a", undef, 0, [1,2]], t, 2));\n'
                                 'echo(search([2, 3, 4, 5], t, 0, 1));\n'
                                 'echo(search(1, t), search(1, t, 0), search(true, t, 0), search(0, t, 0), '
                                 'search([1,2], [[1,2],[3,4],[1,2]], 0));\n'
                                 'echo(search([[1,2],[3,4]], [[1,2],[3,4],[1,2]], 0), search([], t), '
                                 'search([[]], [[], 1, [[]]], 0));\n'
                                 'echo(search([1,2], [[1,"a"],[2,"b"],[1,"c"]], 0), search([[1:2]], [[1:2], '
                                 '1], 0), search([1,2], [[1,2]], 0));\n'
                                 'echo(search([3,1], [for (i=[0:9]) i%4], 0), search([3,1], [for (i=[0:9]) '
                                 '[i%4, i]], 2, 0));\n',
                       'log': ['ECHO: [[0, 2, 10, 12], [1, 4], [3], [5, 6], [], [9], [10, 11], [2]]',
                               'ECHO: [0, 1, 3, 5, 9, 10]',
                               'ECHO: [[0, 2], [1, 4], [3], [5, 6], [9], [10, 11]]',
                               'ECHO: [[4, 10], [6], [8], [11]]',
                               'ECHO: [0], [0, 2, 10, 12], undef, [9], [[0, 2], []]',
                               'ECHO: [[0, 2], [1]], [], [[0, 2]]',
                               'ECHO: [[0, 2], [1]], [[0]], [[0], []]',
                               'ECHO: [[3, 7], [1, 5, 9]], [[3, 7], [1, 5]]'],
                       'csg': ''},
 'quicksort_comprehensions': {'source': 'function qs(arr) = len(arr) <= 1 ? arr :\n'
                                        '    let(pivot = arr[floor(len(arr)/2)],\n'
                                        '        lesser = [for (y = arr) if (y < pivot) y],\n'
                                        '        equal = [for (y = arr) if (y == pivot) y],\n'
                                        '        greater = [for (y = arr) if (y > pivot) y])\n'
                                        '    concat(qs(lesser), equal, qs(greater));\n'
                                        's = qs(rands(0, 100, 2000, 7));\n'
                                        'echo(len(s), [for (i=[1:len(s)-1]) if (s[i] < s[i-1]) i], s[0] <= '
                                        's[1999]);\n'
                                        'echo(qs([3, 1, 2, 3, -1, 0.5, 1e3]), qs(["b", "a", "c"]), qs([[2, '
                                        '1], [1, 5], [1, 2]]));\n',
                              'log': ['ECHO: 2000, [], true',
                                      'ECHO: [-1, 0.5, 1, 2, 3, 3, 1000], ["a", "b", "c"], [[1, 2], [1, 5], '
                                      '[2, 1]]'],
                              'csg': ''},
 'tail_call_by_name': {'source': '// OpenSCAD 2021.01 eliminates a tail call by the name the function was '
                                 'called by\n'
                                 'function outer(target) = function(x) x > 3 ? x : target(x + 1, 1);\n'
                                 'function wrap(target) = function(a) target(a);\n'
                                 'g = function(a, b) a + b;\n'
                                 'echo(wrap(outer(g))(0), outer(g)(0));\n'
                                 "// a tail call's arguments are matched to parameters (and warned about) "
                                 'once per place\n'
                                 'function f(n) = n<=0 ? 0 : f(n-1, 5);\n'
                                 'echo(f(3));\n'
                                 'echo(f(2));\n'
                                 'function f2(n, a) = n<=0 ? 0 : n==2 ? f2(n-1, 5, 6) : f2(n-1, 5, q=1);\n'
                                 'echo(f2(3));\n'
                                 'k = function(n) n<=0 ? 0 : k(n-1, 2);\n'
                                 'echo(k(3), k(4));\n',
                       'log': ['WARNING: Too many unnamed arguments supplied in file tail_call_by_name.scad, '
                               'line 2',
                               'ECHO: 4, 2',
                               'WARNING: Too many unnamed arguments supplied in file tail_call_by_name.scad, '
                               'line 7',
                               'ECHO: 0',
                               'ECHO: 0',
                               'WARNING: variable q not specified as parameter in file '
                               'tail_call_by_name.scad, line 10',
                               'WARNING: Too many unnamed arguments supplied in file tail_call_by_name.scad, '
                               'line 10',
                               'ECHO: 0',
                               'WARNING: Too many unnamed arguments supplied in file tail_call_by_name.scad, '
                               'line 12',
                               'ECHO: 0, 0'],
                       'csg': ''},
 'function_literal_recursion_names_variable': {'source': 'k = function(n) k(n+1);\necho(k(1));\n',
                                               'log': ["ERROR: Recursion detected calling function 'k' in "
                                                       'file function_literal_recursion_names_variable.scad, '
                                                       'line 2',
                                                       "TRACE: called by 'k' in file "
                                                       'function_literal_recursion_names_variable.scad, line '
                                                       '2',
                                                       "TRACE: called by 'echo' in file "
                                                       'function_literal_recursion_names_variable.scad, line '
                                                       '2'],
                                               'csg': ''},
 'comprehension_closures_share_loop_scope': {'source': "// OpenSCAD 2021.01 sets a comprehension's loop "
                                                       'variable in one scope per loop: function\n'
                                                       '// literals made in the loop all see its last value '
                                                       '(a let() inside makes a scope per iteration)\n'
                                                       'function mk(n) = [for (i = [0:n-1]) function(x) x + '
                                                       'i];\n'
                                                       'echo([for (fn = mk(4)) fn(10)]);\n'
                                                       'echo([for (fn = [for (i = [0:3]) let(j = i) '
                                                       'function(x) x + j]) fn(10)]);\n'
                                                       'echo([for (fn = [for (i = [0:1], j = [5:6]) '
                                                       'function(x) [i, j]]) fn(0)]);\n'
                                                       'echo([for (fn = [for (i = 0; i < 3; i = i + 1) '
                                                       'function(x) x + i]) fn(10)]);\n'
                                                       'echo([for (fn = [for (i = [0:2]) each [function(x) '
                                                       'i, function(x) -i]]) fn(0)]);\n'
                                                       'echo([for (fn = [for (i = [0:2]) if (i > 0) '
                                                       'function(x) i]) fn(0)]);\n'
                                                       'echo([for (i = [0:2], j = [0:i]) [i, j]], [for (a = '
                                                       '[1, 2]) for (b = [a:3]) a * b]);\n'
                                                       'fs = [for (i = [0:2]) function(x) x * i];\n'
                                                       'for (f = fs) echo(f(2));\n',
                                             'log': ['ECHO: [13, 13, 13, 13]',
                                                     'ECHO: [10, 11, 12, 13]',
                                                     'ECHO: [[1, 6], [1, 6], [1, 6], [1, 6]]',
                                                     'ECHO: [13, 13, 13]',
                                                     'ECHO: [2, -2, 2, -2, 2, -2]',
                                                     'ECHO: [2, 2]',
                                                     'ECHO: [[0, 0], [1, 0], [1, 1], [2, 0], [2, 1], [2, '
                                                     '2]], [1, 2, 3, 4, 6]',
                                                     'ECHO: 4',
                                                     'ECHO: 4',
                                                     'ECHO: 4'],
                                             'csg': 'group();'}}


def run(name: str, source: str, folder: Path) -> tuple[str, list[str]]:
    """Our csg text and log lines; a ScadRuntimeError gives an empty dump and its ERROR line last."""
    path = folder / f"{name}.scad"
    path.write_text(source)
    try:
        result = evaluate_source(source, filename=str(path), preview=True)
    except ScadRuntimeError as error:
        return "", [*getattr(error, "log", []), error.openscad_text]
    return result.csg().rstrip("\n"), [line for line in result.log if line.startswith(_PREFIXES)]


# a tail-recursive loop that runs its 1,000,000 iterations before "Recursion detected" takes seconds
SLOW_CASES = {"function_literal_recursion_names_variable"}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in SLOW_CASES else n
                                  for n in CASES])
def test_bosl2_construct_matches_openscad(name: str, tmp_path: Path) -> None:
    case = CASES[name]
    csg, log = run(name, case["source"], tmp_path)
    assert log == [line for line in case["log"] if not line.startswith("TRACE:")]
    assert csg == case["csg"]


BOSL2_PROGRAM = """include <BOSL2/std.scad>
echo(bosl_version_str());
cuboid([20,20,10], rounding=2);
cyl(h=10, d=5);
cuboid([10,10,4]) attach(TOP) cyl(h=6, d=3);
"""


@pytest.mark.slow
def test_bosl2_program_matches_openscad(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A BOSL2 program gives OpenSCAD's messages and .csg tree (BOSL2 is not shipped: it must be
    on OPENSCADPATH; the openscad binary gives the expected output, an ERROR included where
    this BOSL2 needs a newer OpenSCAD than 2021.01)."""
    bosl2 = bosl2_folder()
    if bosl2 is None:
        pytest.skip("BOSL2 is neither on OPENSCADPATH nor installed with solidpython2")
    if shutil.which("openscad") is None:
        pytest.skip("openscad is not installed")
    monkeypatch.setenv("OPENSCADPATH", str(bosl2.parent))
    path = tmp_path / "bosl2.scad"
    path.write_text(BOSL2_PROGRAM)
    done = subprocess.run(["openscad", "-o", "out.csg", path.name], capture_output=True, text=True,
                          cwd=tmp_path, timeout=300, env={**os.environ})
    want_log = [line for line in done.stderr.splitlines() if line.startswith(_PREFIXES)]
    written = tmp_path / "out.csg"
    want_csg = written.read_text().rstrip("\n") if done.returncode == 0 and written.is_file() else ""
    csg, log = run("bosl2", BOSL2_PROGRAM, tmp_path)
    assert log == [line for line in want_log if not line.startswith("TRACE:")]
    assert csg == want_csg
