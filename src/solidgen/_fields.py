"""`dataclasses.Field` records for classes that behave as dataclasses without being made by `dataclass()`.

`dataclass()` compiles several generated functions per class, which for the
AST and CSG node classes was a large part of the start-up of a preview
(`solidgen.scad.ast`, `solidgen.csg.nodes` write their methods out instead).
Recording the same fields keeps `dataclasses.fields()`, `replace()` and
`is_dataclass()` working on them.
"""

from __future__ import annotations

import dataclasses
from typing import Any


def dataclass_field(name: str, annotation: str, **options: Any) -> dataclasses.Field:
    """The Field `dataclass()` would record for `name: annotation = field(**options)`.

    `kw_only` should be given (True or False): `dataclass()` resolves it for every field.
    """
    made = dataclasses.field(**options)
    made.name, made.type = name, annotation
    made._field_type = dataclasses._FIELD  # type: ignore[attr-defined]  # the mark fields() selects on
    return made
