"""The `solidgen` command's entry point: errors as one line, and a fast path past typer.

A plain `solidgen render MODEL --preview -o OUT` (the interactive preview) goes
straight to the renderer: importing typer and click costs a noticeable part of
a quarter-second process. Every other command line is typer's (cli.main).
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Callable

DEBUG = {"on": False}  # set by `--debug` (cli.main's root callback)


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:  # noqa: ANN001
    from solidgen.errors import GeometryErrorWarning, GeometryWarning

    if issubclass(category, GeometryWarning):
        print(f"{'ERROR' if issubclass(category, GeometryErrorWarning) else 'WARNING'}: {message}", file=sys.stderr)
    else:
        print(warnings.formatwarning(message, category, filename, lineno, line), end="", file=sys.stderr)


def guarded(run: Callable[[], object]) -> None:
    """Run a command, turning solidgen's errors into `ERROR: ...` and exit code 1 (tracebacks with --debug)."""
    from solidgen.errors import SolidgenError

    warnings.showwarning = _show_warning
    try:
        run()
    except SolidgenError as err:
        if DEBUG["on"]:
            raise
        print(f"ERROR: {err}", file=sys.stderr)
        sys.exit(1)
    except Exception as err:  # a bug of ours: one line unless --debug
        if DEBUG["on"]:
            raise
        print(f"ERROR: internal error: {type(err).__name__}: {err} (run with --debug for the traceback)",
              file=sys.stderr)
        sys.exit(1)


def main() -> None:
    """Entry point of the `solidgen` command."""
    argv = sys.argv[1:]
    if argv == ["--version"]:
        from solidgen import __version__

        print(f"solidgen {__version__}")
        return
    from solidgen.cli.preview import plain_preview_args

    plain = plain_preview_args(argv)
    if plain is not None:
        from solidgen.cli.preview import render_plain_preview

        guarded(lambda: render_plain_preview(**plain))
        return
    from solidgen.cli.main import app

    guarded(app)  # standalone: click reports usage errors itself, with exit code 2


if __name__ == "__main__":
    main()
