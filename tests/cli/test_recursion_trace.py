"""The TRACE lines after an ERROR, or a --hardwarnings WARNING, as openscad 2021.01 prints them
(recorded from the binary): the twelve innermost instantiations under way (an `if` is one, and so
are builtins such as translate and for), innermost first, less a line said five times in a row."""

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
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_an_errors_trace(tmp_path: Path, render_cli, name: str) -> None:
    source, expected = CASES[name]
    (tmp_path / f"{name}.scad").write_text(source)
    code, _ = render_cli(["-o", f"{name}.echo", f"{name}.scad"], tmp_path)
    assert code == 0 and (tmp_path / f"{name}.echo").read_text() == expected


def test_a_hard_warnings_trace(tmp_path: Path, render_cli) -> None:
    (tmp_path / "hw.scad").write_text(
        "module a(n) { if (n > 0) a(n - 1); else translate([1, 0, 0]) cube(size); }\na(20);\n")
    code, _ = render_cli(["--hardwarnings", "-o", "hw.echo", "hw.scad"], tmp_path)
    expected = ("WARNING: Ignoring unknown variable 'size' in file hw.scad, line 1\n"
                + _trace("hw.scad", ("cube", 1), ("translate", 1), *[("if", 1), ("a", 1)] * 5))
    assert (tmp_path / "hw.echo").read_text() == expected
