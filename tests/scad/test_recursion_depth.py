"""How deep .scad recursion goes before "Recursion detected": as deep as openscad 2021.01 goes
with its default 8 MiB stack (measured with the binary), never into a Python crash."""

from __future__ import annotations

import pytest

from solidgen.scad.evaluator import evaluate_source
from solidgen.scad.runtime_errors import ScadRuntimeError

COUNT = "function f(n) = n == 0 ? 0 : 1 + f(n - 1);\necho(f({n}));\n"
NEST = 'module m(n) {{ if (n > 0) m(n - 1); else echo("bottom"); }}\nm({n});\n'


def test_function_recursion_reaches_openscads_depth() -> None:
    assert evaluate_source(COUNT.format(n=8595)).log == ["ECHO: 8595"]
    with pytest.raises(ScadRuntimeError, match="Recursion detected calling function 'f'"):
        evaluate_source(COUNT.format(n=8596))


def test_module_recursion_reaches_openscads_depth() -> None:
    assert evaluate_source(NEST.format(n=3461)).log == ['ECHO: "bottom"']
    with pytest.raises(ScadRuntimeError, match="Recursion detected calling module 'm'"):
        evaluate_source(NEST.format(n=3462))


@pytest.mark.parametrize("body", [
    "n == 0 ? 0 : max([for (i = [0:0]) 1 + f(n - 1)])",
    "n == 0 ? 0 : lookup(0, [[0, f(n - 1) + 1], [1, 0]])",
    "assert(n >= 0) let(m = n - 1) n == 0 ? 0 : [f(m)][0] + 1",
])
def test_recursion_through_builtins_and_comprehensions_stops_cleanly(body: str) -> None:
    """More Python frames a level than the plain case: the same limit and a clean error, no crash
    (openscad stops these shapes somewhat earlier, its frames for them being bigger)."""
    assert evaluate_source(f"function f(n) = {body};\necho(f(8595));").log == ["ECHO: 8595"]
    with pytest.raises(ScadRuntimeError, match="Recursion detected calling function 'f'"):
        evaluate_source(f"function f(n) = {body};\necho(f(20000));")
