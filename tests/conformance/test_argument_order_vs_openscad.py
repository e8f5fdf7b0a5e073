"""Random programs of calls whose arguments and defaults echo or warn: solidgen's .echo text is
openscad's, line for line (which arguments are evaluated, in what order, what is warned first),
through the closures and through the generated code (the loops call each function 40 times)."""

from __future__ import annotations

import random
import sys
from pathlib import Path

import pytest

from solidgen.cli import main as cli_main

pytestmark = pytest.mark.slow

_NAMES = ("a", "b", "c", "size", "r", "h", "x1", "longname", "v", "center", "t", "q")
_SEEDS = range(24)


def random_program(seed: int) -> str:
    """Four functions or modules with plain, literal, echoing and unknown-variable defaults, and
    25 calls of them with positional, named, repeated, unknown and `$` arguments, most echoing."""
    rng = random.Random(seed)
    lines, definitions = [], []
    for k in range(4):
        params = rng.sample(_NAMES, rng.randint(0, 5))
        written = []
        for p in params:
            roll = rng.random()
            if roll < 0.3:
                written.append(p)
            elif roll < 0.6:
                written.append(f"{p} = {rng.randint(0, 9)}")
            elif roll < 0.8:
                written.append(f'{p} = echo("d{k}{p}") {rng.randint(0, 9)}')
            else:
                written.append(f"{p} = {rng.choice(['zz', 'undefined_name', 'a'])}")
        body = f"[{', '.join(params)}]" if params else "0"
        if rng.random() < 0.5:
            lines.append(f"function f{k}({', '.join(written)}) = {body};")
            definitions.append(f"f{k}")
        else:
            lines.append(f"module m{k}({', '.join(written)}) echo({body});")
            definitions.append(f"m{k}")

    def argument(i: int) -> str:
        value = f'echo("e{i}") {i}' if rng.random() < 0.7 else str(i)
        return f"{rng.choice(_NAMES + ('$fn', 'zz'))} = {value}" if rng.random() < 0.4 else value

    for _ in range(25):
        name = rng.choice(definitions)
        call = f"{name}({', '.join(argument(j) for j in range(rng.randint(0, 6)))})"
        if name[0] == "m":
            lines.append(f"{call};")
        elif rng.random() < 0.5:
            lines.append(f"echo([for (i = [0:39]) {call}]);")
        else:
            lines.append(f"echo({call});")
    return "\n".join(lines) + "\n"


def test_programs_exercise_what_they_should() -> None:
    program = random_program(5)
    assert "function" in program and "module" in program and "[0:39]" in program and "$fn =" in program


def _solidgen_echo(source: str, folder: Path, monkeypatch: pytest.MonkeyPatch) -> str:
    (folder / "in.scad").write_text(source)
    monkeypatch.chdir(folder)
    monkeypatch.setattr(sys, "argv", ["solidgen", "render", "-o", "out.echo", "in.scad"])
    try:
        cli_main.main()
    except SystemExit as stop:
        assert not stop.code, source
    return (folder / "out.echo").read_text()


@pytest.mark.parametrize("codegen", ["closures", "generated"])
def test_echo_text_is_openscads(openscad, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, codegen: str) -> None:
    monkeypatch.setenv("SOLIDGEN_NO_CODEGEN", "1" if codegen == "closures" else "0")
    sources = [random_program(seed) for seed in _SEEDS]
    expected = openscad.run_many(sources, "echo")
    differing = [seed for seed, source in zip(_SEEDS, sources)
                 if _solidgen_echo(source, tmp_path, monkeypatch) != expected[source]]
    assert differing == []
