"""The TRACE lines after an ERROR, or a --hardwarnings WARNING, as openscad 2021.01 prints them
(recorded from the binary): the twelve innermost instantiations under way (an `if` is one, and so
are builtins such as translate and for, and every builtin function call), innermost first, less a
line said five times in a row. A call past the depth limit is no frame of its own error's TRACE."""

from __future__ import annotations

from pathlib import Path

import pytest


def _trace(file: str, *frames: tuple[str, int]) -> str:
    return "".join(f"TRACE: called by '{name}' in file {file}, line {line}\n" for name, line in frames)


CASES = {
    "rec": ("module m(n) { if (n > 0) m(n + 1); }\nm(1);\n",
            "ERROR: Recursion detected calling module 'm' in file rec.scad, line 1\n"
            + _trace("rec.scad", *[("m", 1), ("if", 1)] * 6)),
    "builtins": ("module m(n) { for (i = [0:0]) translate([1, 0, 0]) { union() { m(n + 1); } } }\nm(1);\n",
                 "ERROR: Recursion detected calling module 'm' in file builtins.scad, line 1\n"
                 + _trace("builtins.scad", *[("m", 1), ("union", 1), ("translate", 1), ("for", 1)] * 3)),
    "function": ("function f(n) = n > 0 ? 1 + f(n + 1) : 0;\nmodule show() { if (true) echo(f(1)); }\nshow();\n",
                 "ERROR: Recursion detected calling function 'f' in file function.scad, line 1\n"
                 + _trace("function.scad", *[("f", 1)] * 5)),
    "call_line": ("function f(n) =\n  n > 0 ?\n  1 +\n  f(n + 1) : 0;\necho(f(1));\n",
                  "ERROR: Recursion detected calling function 'f' in file call_line.scad, line 4\n"
                  + _trace("call_line.scad", *[("f", 4)] * 5)),
    "short": ('module b() assert(false, "no");\nmodule a() { if (true) { b(); } else cube(1); }\na();\n',
              "ERROR: Assertion 'false' failed: \"no\" in file short.scad, line 1\n"
              + _trace("short.scad", ("assert", 1), ("b", 2), ("if", 2), ("a", 3))),
    "assert_in_max": ("function f(x) = assert(x > 0) x;\necho(max(f(-1), 2));\n",
                      "ERROR: Assertion '(x > 0)' failed in file assert_in_max.scad, line 1\n"
                      + _trace("assert_in_max.scad", ("f", 2), ("max", 2), ("echo", 2))),
    "assert_in_concat": ("function f(x) = assert(x > 0) x;\na = concat([1], [f(-1)]);\n",
                         "ERROR: Assertion '(x > 0)' failed in file assert_in_concat.scad, line 1\n"
                         + _trace("assert_in_concat.scad", ("f", 2), ("concat", 2))),
    "assert_in_loop": ("function f(x) = assert(x > 0) x;\nv = [for (i = [0:1]) norm([f(i - 1), 1])];\n",
                       "ERROR: Assertion '(x > 0)' failed in file assert_in_loop.scad, line 1\n"
                       + _trace("assert_in_loop.scad", ("f", 2), ("norm", 2))),
    "through_max": ("function f(n) = max(f(n + 1), 1);\na = f(0);\n",
                    "ERROR: Recursion detected calling function 'f' in file through_max.scad, line 1\n"
                    + _trace("through_max.scad", *[("max", 1), ("f", 1)] * 6)),
    "through_let_norm": ("function f(n) = n < 0 ? 0 : let(x = norm([f(n + 1), 1])) x;\necho(f(0));\n",
                         "ERROR: Recursion detected calling function 'f' in file through_let_norm.scad, line 1\n"
                         + _trace("through_let_norm.scad", *[("norm", 1), ("f", 1)] * 6)),
    "mutual": ("function f(n) = n > 0 ? g(n) : 0;\nfunction g(n) = 1 + f(n + 1);\na = f(1);\n",
               "ERROR: Recursion detected calling function 'f' in file mutual.scad, line 2\n"
               + _trace("mutual.scad", *[("g", 1), ("f", 2)] * 6)),
    "literal": ("f = function(n) max(f(n + 1), 1);\na = f(0);\n",
                "ERROR: Recursion detected calling function 'f' in file literal.scad, line 1\n"
                + _trace("literal.scad", *[("max", 1), ("f", 1)] * 6)),
}


@pytest.mark.parametrize("codegen", ["closures", "generated"])
@pytest.mark.parametrize("name", sorted(CASES))
def test_an_errors_trace(echo_text, name: str, codegen: str) -> None:
    source, expected = CASES[name]
    assert echo_text(name, source, codegen) == expected


def test_a_hard_warnings_trace(tmp_path: Path, render_cli) -> None:
    (tmp_path / "hw.scad").write_text(
        "module a(n) { if (n > 0) a(n - 1); else translate([1, 0, 0]) cube(size); }\na(20);\n")
    code, _ = render_cli(["--hardwarnings", "-o", "hw.echo", "hw.scad"], tmp_path)
    expected = ("WARNING: Ignoring unknown variable 'size' in file hw.scad, line 1\n"
                + _trace("hw.scad", ("cube", 1), ("translate", 1), *[("if", 1), ("a", 1)] * 5))
    assert (tmp_path / "hw.echo").read_text() == expected


def test_a_hard_warning_of_a_builtin_names_it(tmp_path: Path, render_cli) -> None:
    (tmp_path / "hw.scad").write_text('function g(v) = norm(v);\na = max(g("x"), 1);\n')
    code, _ = render_cli(["--hardwarnings", "-o", "hw.echo", "hw.scad"], tmp_path)
    assert (tmp_path / "hw.echo").read_text() == ("WARNING: max() parameter could not be converted in file hw.scad, "
                                                 "line 2\n" + _trace("hw.scad", ("max", 2)))
