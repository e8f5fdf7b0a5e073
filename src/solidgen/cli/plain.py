"""`solidgen render ...` read without typer, for the command lines that need none of its help.

typer, click, rich and pydantic take about a third of a second to import here, more than a small
model takes to evaluate, and a Makefile or a test runner calls `render` once per model. A render
command line made only of render's own options (in any order, openscad's included) is read here
into the same arguments typer would give `render`; anything else (--help, a misspelt option, a
missing value, a bad number) returns None, and typer reads it and reports what is wrong.
"""

from __future__ import annotations

from pathlib import Path

_FLAG, _VALUE, _PATH, _INT, _LIST = "flag", "value", "path", "int", "list"

# option -> (render's parameter, kind); kept equal to cli.main.render's options (a test checks it)
OPTIONS: dict[str, tuple[str, str]] = {
    "-o": ("output", _PATH), "--output": ("output", _PATH),
    "-D": ("define", _LIST),
    "--camera": ("camera", _VALUE),
    "--imgsize": ("imgsize", _VALUE),
    "--edges": ("edges", _FLAG),
    "--axes": ("axes", _FLAG),
    "--preview": ("preview", _FLAG),
    "--animate": ("animate", _INT),
    "-p": ("param_file", _PATH),
    "-P": ("param_set", _VALUE),
    "--hardwarnings": ("hardwarnings", _FLAG),
    "--check-parameters": ("check_parameters", _VALUE),
    "--check-parameter-ranges": ("check_parameter_ranges", _VALUE),
    "-q": ("quiet", _FLAG), "--quiet": ("quiet", _FLAG),
    "-d": ("deps_file", _PATH),
    "-m": ("make_command", _VALUE),
    "--export-format": ("export_format", _VALUE),
    "--render": ("full_render", _FLAG),
    "--viewall": ("viewall", _FLAG),
    "--autocenter": ("autocenter", _FLAG),
    "--colorscheme": ("colorscheme", _VALUE),
    "--projection": ("projection", _VALUE),
    "--view": ("view", _VALUE),
}


def render_args(argv: list[str]) -> dict[str, object] | None:
    """The keyword arguments of `commands.render_command` for `argv` (the words after `solidgen`),
    or None when it is not a plain `render` command line."""
    if not argv or argv[0] != "render":
        return None
    found: dict[str, object] = {"define": []}
    models: list[str] = []
    words = iter(argv[1:])
    for word in words:
        if not word.startswith("-") or word == "-":
            models.append(word)
            continue
        name, attached = _split(word)
        if name not in OPTIONS:
            return None  # --help, --no-edges, --debug in the wrong place, ...: typer's job
        param, kind = OPTIONS[name]
        if kind == _FLAG:
            if attached is not None:
                return None
            found[param] = True
            continue
        value = attached if attached is not None else next(words, None)
        if value is None:
            return None
        if kind == _LIST:
            found[param].append(value)  # type: ignore[union-attr]
        elif kind == _PATH:
            found[param] = Path(value)
        elif kind == _INT:
            try:
                found[param] = int(value)
            except ValueError:
                return None
        else:
            found[param] = value
    if len(models) != 1 or "output" not in found:
        return None
    found["model"] = Path(models[0])
    return found


def _split(word: str) -> tuple[str, str | None]:
    """An option word as its name and the value attached to it (`--x=v`, `-ov`), if any."""
    if word.startswith("--"):
        name, equals, value = word.partition("=")
        return name, value if equals else None
    if len(word) > 2 and OPTIONS.get(word[:2], ("", _FLAG))[1] != _FLAG:
        return word[:2], word[2:]
    return word, None
