"""The `solidgen` command's entry point: errors as one line, and a fast path past typer.

A plain `solidgen render ...` command line (render's own options only, see
cli.plain) goes straight to the renderer: importing typer, click and pydantic
costs more than a small model takes to evaluate. A preview's process also starts
OpenBLAS with one thread and lets malloc keep freed memory (`one_blas_thread`,
`keep_freed_memory`). Every other command line is typer's (cli.main).
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Callable

DEBUG = {"on": False}  # set by `--debug` (cli.main's root callback)


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:  # noqa: ANN001
    from solidgen.errors import GeometryErrorWarning, GeometryWarning
    from solidgen.scad.utf8 import write_raw_bytes

    if issubclass(category, GeometryWarning):
        write_raw_bytes(sys.stderr)  # a file name from the source keeps its bytes, as openscad prints it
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


_BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS")


def one_blas_thread() -> None:
    """Start numpy's OpenBLAS with one thread, unless the user chose a number (call before numpy loads).

    Its worker threads start and spin inside `import numpy` (measured on two cores: a third of the
    import's CPU time, 0.1 s); a preview's matrix products are 3x3 ones, which no thread speeds up.
    """
    import os

    if not any(os.environ.get(name) for name in _BLAS_THREAD_VARIABLES):
        os.environ["OPENBLAS_NUM_THREADS"] = "1"


# glibc's mallopt parameters, and the values a preview sets: blocks up to 32 MiB (glibc's largest
# threshold) come from the heap, and freed memory stays there for the next block.
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
_KEEP_BYTES, _MAP_ABOVE_BYTES = 1 << 30, 32 << 20


def keep_freed_memory() -> None:
    """Let malloc reuse freed large blocks instead of mapping fresh pages for each one (glibc only).

    A ray cast makes dozens of temporaries of a few MiB each; by default glibc maps every one with
    mmap and unmaps it when freed, so each costs its page faults again (in a short process, whose
    threshold has not yet adapted, about a third of the first cast's time). Only for the command's
    own process: a library must not retune its host's allocator.
    """
    import os

    try:
        if not os.confstr("CS_GNU_LIBC_VERSION"):
            return
        import ctypes

        libc = ctypes.CDLL(None)
        libc.mallopt(_M_MMAP_THRESHOLD, _MAP_ABOVE_BYTES)
        libc.mallopt(_M_TRIM_THRESHOLD, _KEEP_BYTES)
    except (AttributeError, OSError, ValueError):  # not glibc, or no C library to be found: as it was
        return


def main() -> None:
    """Entry point of the `solidgen` command."""
    argv = sys.argv[1:]
    if argv == ["--version"]:
        from solidgen import __version__

        print(f"solidgen {__version__}")
        return
    from solidgen.cli.plain import render_args

    plain = render_args(argv)
    if plain is not None:
        from solidgen.cli.commands import render_command

        if plain.get("preview"):
            one_blas_thread()
            keep_freed_memory()
        guarded(lambda: render_command(**plain))
        return
    from solidgen.cli.main import app

    guarded(app)  # standalone: click reports usage errors itself, with exit code 2


if __name__ == "__main__":
    main()
