"""`<`, `<=`, `>`, `>=` and `==` on vectors, nested ones too: openscad 2021.01's results and
warnings (recorded from the binary with `openscad -o x.echo x.scad`), at a cost linear in size."""

from __future__ import annotations

from pathlib import Path

from solidgen.scad import operators
from solidgen.scad.evaluator import evaluate_file

MIXED = """\
echo([1, "a"] < [1, 2], [1, "a"] > [1, 2], [1, "a"] <= [2, 2], [2, "a"] >= [1, 2]);
echo([[1, 2], 3] < [[1, 2], 4], [[1, "x"], 3] < [[1, 2], 4], [[1, 2]] < [[1, 2], 0], [[0, 1/0]] < [[0, 0/0]]);
echo([undef] < [undef], [[1, 2], 3] >= [[1, 2]], [[2], "a"] > [[1], 5]);
"""
MIXED_ECHO = """\
WARNING: undefined operation (string < number)
\tin vector comparison at index 1 in file mixed.scad, line 1
WARNING: undefined operation (number < string)
\tin vector comparison at index 1 in file mixed.scad, line 1
ECHO: undef, undef, true, true
WARNING: undefined operation (string < number)
\tin vector comparison at index 1
\tin vector comparison at index 0 in file mixed.scad, line 2
ECHO: true, undef, true, false
WARNING: operation undefined (undefined < undefined)
\tin vector comparison at index 0 in file mixed.scad, line 3
ECHO: undef, true, true
""".splitlines()

DEEP = """\
function nest(n, leaf) = n == 0 ? leaf : [nest(n - 1, leaf), 1];
a = nest(25, 1); b = nest(25, 2);
echo(a < b, a > b, a <= b, a >= b, a == b, a < a, a <= a);
c = nest(25, "x");
echo(a < c, c < c);
"""
DEEP_ECHO = ["ECHO: true, false, true, false, false, false, true",
             "WARNING: undefined operation (number < string)",
             *["\tin vector comparison at index 0"] * 24,
             "\tin vector comparison at index 0 in file deep.scad, line 5",
             "ECHO: undef, false"]


def _log(tmp_path: Path, name: str, source: str) -> list[str]:
    path = tmp_path / name
    path.write_text(source)
    return "\n".join(evaluate_file(path).log).splitlines()


def test_mixed_vectors_warn_as_openscad(tmp_path: Path) -> None:
    assert _log(tmp_path, "mixed.scad", MIXED) == MIXED_ECHO


def test_nested_vectors_25_deep(tmp_path: Path, monkeypatch) -> None:
    calls = 0
    both_ways = operators._both_ways

    def counted(x, y):
        nonlocal calls
        calls += 1
        return both_ways(x, y)

    monkeypatch.setattr(operators, "_both_ways", counted)
    assert _log(tmp_path, "deep.scad", DEEP) == DEEP_ECHO
    # 9 comparisons of vectors 25 deep with 2 elements a level: one element pair each per level
    # and comparison (2 ** 25 pairs each when every level compared both ways on its own)
    assert calls <= 9 * 25 * 2
