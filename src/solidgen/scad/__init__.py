"""The OpenSCAD language front end.

grammar.lark (the 2021.01 grammar), parser (`parse`: source -> ast.File),
build (parse tree -> AST), ast (immutable nodes with positions), literals
(number and string decoding), errors (`ScadSyntaxError`).  The evaluator
comes later.
"""

from solidgen.scad.errors import ScadSyntaxError
from solidgen.scad.parser import parse

__all__ = ["ScadSyntaxError", "parse"]
