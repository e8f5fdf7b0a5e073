"""`parse`: OpenSCAD source text to a solidgen.scad.ast.File, or a ScadSyntaxError.

Two parsers read the one grammar (grammar.lark).  fast_parser, a hand-written
recursive-descent parser, accepts what the grammar accepts about 10x faster;
whatever it does not accept goes to the lark LALR parser (lark_parser:
imported and built only then), the reference for the AST and the one source
of syntax error messages.
"""

from __future__ import annotations

import gc

from solidgen.scad import ast, fast_parser


def parse(source: str, *, filename: str = "<string>") -> ast.File:
    """Parse OpenSCAD 2021.01 source into an AST.

    Args:
        source: the text of a .scad file.
        filename: the name positions and error messages refer to.

    Returns:
        The file's top-level statements, every node with its (file, line, column).

    Raises:
        ScadSyntaxError: where OpenSCAD would report a parser error; the message
            names file:line:column, what was unexpected and what would be right.
    """
    # the AST is acyclic: pausing the cycle collector saves ~30% on large files
    collecting = gc.isenabled()
    gc.disable()
    try:
        try:
            return fast_parser.parse(source, filename)
        except fast_parser.NotHandled:
            pass  # lark decides, and words the error (outside this handler: no chained context)
        return _lark_parse(source, filename)
    finally:
        if collecting:
            gc.enable()


def parse_lalr(source: str, *, filename: str = "<string>") -> ast.File:
    """`parse` by the lark LALR parser alone: the reference the fast parser is tested against.

    Raises:
        ScadSyntaxError: as `parse`.
    """
    collecting = gc.isenabled()
    gc.disable()
    try:
        return _lark_parse(source, filename)
    finally:
        if collecting:
            gc.enable()


def _lark_parse(source: str, filename: str) -> ast.File:
    from solidgen.scad.lark_parser import parse_lark

    return parse_lark(source, filename)
