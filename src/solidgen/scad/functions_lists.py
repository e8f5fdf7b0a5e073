"""OpenSCAD 2021.01's vector and string builtins: len concat lookup str chr ord search min max norm cross."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING

from solidgen.scad import utf8
from solidgen.scad.format import echo_repr, str_text
from solidgen.scad.operators import all_floats, binary, dot, equals, is_true
from solidgen.scad.values import UNDEF, Range, Value

if TYPE_CHECKING:
    from solidgen.scad.functions import Call




def _is_num(v: Value) -> bool:
    return isinstance(v, float) and not isinstance(v, bool)


def _ignore(_: str) -> None:
    return None


def _less(a: Value, b: Value) -> bool:
    """Value's `<` as min/max use it: false across types."""
    return is_true(binary("<", a, b, _ignore))


def _range_values(r: Range) -> list[float]:
    if r.step == 0 or math.isnan(r.step) or (r.step > 0) != (r.end >= r.start):
        return [] if r.step == 0 or r.start != r.end else [r.start]
    count = int(math.floor((r.end - r.start) / r.step + 1e-9)) + 1 if math.isfinite(r.end - r.start) else 0
    return [r.start + i * r.step for i in range(min(count, 1_000_000))]


def _extreme(name: str, better: Callable[[Value, Value], bool]) -> Callable[[Call], Value]:
    # a vector of numbers only: Python's min/max, which keep the first best by float's own < and >
    of_floats = min if name == "min" else max

    def builtin(call: Call) -> Value:
        args = call.all_args()
        if not args:
            call.argcount_warning(name)
            return UNDEF
        first = args[0]
        if len(args) == 1 and isinstance(first, tuple) and first:
            if all_floats(first):
                return of_floats(first)
            best = first[0]
            for v in first[1:]:
                if better(v, best):
                    best = v
            return best
        if _is_num(first):
            best_n = first
            for v in args[1:]:
                if not _is_num(v):
                    call.convert_warning(name)
                    return UNDEF
                if better(v, best_n):
                    best_n = v
            return best_n
        call.convert_warning(name)
        return UNDEF
    builtin.__name__ = name
    builtin.__doc__ = f"`{name}(a, b, ...)` of numbers or `{name}(vector)` of any values."
    return builtin


def norm(call: Call) -> Value:
    """`norm(v)`: the Euclidean length of a vector of numbers."""
    args = call.all_args()
    if len(args) != 1:
        call.argcount_warning("norm")
        return UNDEF
    v = args[0]
    if not isinstance(v, tuple):
        return UNDEF
    if all_floats(v):  # the loop's sum, in its order, without a call an element
        return math.sqrt(dot(v, v))
    total = 0.0
    for x in v:
        if not _is_num(x):
            call.warn("Incorrect arguments to norm()")
            return UNDEF
        total += x * x
    return math.sqrt(total)


def cross(call: Call) -> Value:
    """`cross(a, b)`: the 3D cross product, or the scalar one of two 2D vectors."""
    args = call.all_args()
    if len(args) != 2:
        call.warn("Invalid number of parameters for cross()")
        return UNDEF
    a, b = args
    if not (isinstance(a, tuple) and isinstance(b, tuple)):
        call.warn("Invalid type of parameters for cross()")
        return UNDEF
    if len(a) != len(b) or len(a) not in (2, 3):
        call.warn("Invalid vector size of parameter for cross()")
        return UNDEF
    both = a + b
    # a problem only where some element is not a finite number: then element by element, as OpenSCAD checks
    if not (all_floats(both) and all(map(math.isfinite, both))):
        for x, y in zip(a, b):
            problem = ("" if not (_is_num(x) and _is_num(y)) else " (NaN)" if math.isnan(x) or math.isnan(y)
                       else " (INF)" if math.isinf(x) or math.isinf(y) else None)
            if problem is not None:
                call.warn(f"Invalid value{problem} in parameter vector for cross()")
                return UNDEF
    if len(a) == 2:
        return a[0] * b[1] - a[1] * b[0]
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def len_(call: Call) -> Value:
    """`len(x)`: characters of a string (glib's count, see scad.utf8), elements of a vector."""
    args = call.all_args()
    if len(args) != 1:
        call.argcount_warning("len")
        return UNDEF
    if isinstance(args[0], str):
        return float(utf8.length(args[0]))
    if isinstance(args[0], tuple):
        return float(len(args[0]))
    call.convert_warning("len")
    return UNDEF


def concat(call: Call) -> Value:
    """`concat(a, b, ...)`: vectors spliced, other values appended."""
    return concat_values(call.all_args())


def concat_values(values: Sequence[Value]) -> Value:
    """concat() of argument values already evaluated (it reads every argument, in order, and never warns)."""
    if len(values) == 2 and type(values[0]) is tuple:  # concat(v, w) and concat(p, 1): one tuple made
        first, second = values
        return first + second if type(second) is tuple else (*first, second)
    out: list[Value] = []
    for v in values:
        if isinstance(v, tuple):
            out.extend(v)
        else:
            out.append(v)
    return tuple(out)


def _pair(v: Value) -> tuple[float, float] | None:
    if isinstance(v, tuple) and len(v) == 2 and _is_num(v[0]) and _is_num(v[1]):
        return v[0], v[1]
    return None


def lookup(call: Call) -> Value:
    """`lookup(key, [[k, v], ...])`: linear interpolation, clamped at the ends."""
    args = call.all_args()
    if len(args) != 2:
        call.argcount_warning("lookup")
        return UNDEF
    key, table = args
    if not _is_num(key):
        call.warn(f"lookup({echo_repr(key)}, ...) first argument is not a number")
        return UNDEF
    if not isinstance(table, tuple) or not table:
        return UNDEF
    first = _pair(table[0])
    if first is None:
        return UNDEF
    low_p, low_v = high_p, high_v = first
    for entry in table[1:]:
        pair = _pair(entry)
        if pair is None:
            continue
        p, v = pair
        if p <= key and (p > low_p or low_p > key):
            low_p, low_v = p, v
        if p >= key and (p < high_p or high_p < key):
            high_p, high_v = p, v
    if key <= low_p:
        return high_v
    if key >= high_p:
        return low_v
    f = (key - low_p) / (high_p - low_p)
    return high_v * f + low_v * (1 - f)


def str_(call: Call) -> Value:
    """`str(a, b, ...)`: the arguments' text, concatenated (raw bytes joined as bytes join)."""
    return str_values(call.all_args())


def str_values(values: Iterable[Value]) -> Value:
    """str() of argument values already evaluated (it reads every argument, in order, and never warns)."""
    return utf8.canonical("".join([v if type(v) is str else str_text(v) for v in values]))


def _chr_text(v: Value) -> str:
    if _is_num(v):
        if not math.isfinite(v) or not 0 < v < 2 ** 32:
            return ""
        cp = int(v)
        if cp > 0x10FFFF or 0xD800 <= cp <= 0xDFFF or cp == 0:
            return ""
        return chr(cp)
    if isinstance(v, tuple):
        return "".join(_chr_text(x) for x in v)
    if isinstance(v, Range):
        return "".join(_chr_text(x) for x in _range_values(v))
    return ""


def chr_(call: Call) -> Value:
    """`chr(n, [n, ...], ...)`: the characters of Unicode code points; invalid ones give ""."""
    return chr_values(call.all_args())


def chr_values(values: Iterable[Value]) -> Value:
    """chr() of argument values already evaluated (it reads every argument, in order, and never warns)."""
    return "".join([_chr_text(v) for v in values])


def ord_(call: Call) -> Value:
    """`ord(c)`: the code point of a string's first character."""
    args = call.all_args()
    if len(args) > 1:
        call.warn(f"ord() called with {len(args)} arguments, only 1 argument expected")
    if len(args) != 1:
        return UNDEF
    v = args[0]
    if not isinstance(v, str):
        call.warn(f"ord() argument {echo_repr(v)} is not of type string")
        return UNDEF
    if utf8.has_raw_bytes(v):  # 2021.01 validates the whole string, not only its first character
        call.warn(f"ord() argument '{v}' is not a valid utf8 string")
        return UNDEF
    return float(ord(v[0])) if v else UNDEF


def _as_unsigned(v: Value) -> int:
    x = v if _is_num(v) else 0.0
    if math.isnan(x) or not -9.2e18 < x < 9.2e18:
        return 0
    return int(x) & 0xFFFFFFFF


def _matches(find: Value, entry: Value, col: int) -> bool:
    if col == 0 and equals(find, entry):
        return True
    return isinstance(entry, tuple) and col < len(entry) and equals(find, entry[col])


def _scan(find: Value, rows: tuple, col: int, per_match: int) -> list[int]:
    """The rows `find` matches (the row itself when col is 0, or its element `col`), in order;
    at most `per_match` of them (0: all). A number is compared without the general equals()."""
    if type(find) is not float:
        if _key(find) is None:
            return _find(lambda j: _matches(find, rows[j], col), len(rows), per_match)
        return _scan_plain(find, rows, col, per_match)
    hits: list[int] = []
    for j, entry in enumerate(rows):
        kind = type(entry)
        if (kind is float and col == 0 and entry == find) or (
                kind is tuple and col < len(entry) and type(entry[col]) is float and entry[col] == find):
            hits.append(j)
            if per_match != 0 and len(hits) >= per_match:
                break
    return hits


def _scan_plain(find: Value, rows: tuple, col: int, per_match: int) -> list[int]:
    """_scan of a `find` that has a _key (no NaN, range or function in it): whatever OpenSCAD's ==
    finds equal to it is equal to it by Python's == too, so that test (in C) goes first and
    equals() only confirms (Python also finds 1 == true, and a NaN equal to itself)."""
    hits: list[int] = []
    for j, entry in enumerate(rows):
        if (col == 0 and entry == find and equals(find, entry)) or (
                type(entry) is tuple and col < len(entry) and entry[col] == find and equals(find, entry[col])):
            hits.append(j)
            if per_match != 0 and len(hits) >= per_match:
                break
    return hits


def _key(value: Value) -> object:
    """A hashable key equal for values OpenSCAD's == finds equal; None where == is not plain
    equality (NaN never equals itself; ranges and functions compare otherwise)."""
    kind = type(value)
    if kind is float:
        return None if math.isnan(value) else value
    if kind is str:
        return ("s", value)
    if kind is bool:
        return ("b", value)
    if kind is tuple:
        keys = []
        for item in value:
            k = _key(item)
            if k is None:
                return None
            keys.append(k)
        return ("t", tuple(keys))
    if value is UNDEF:
        return ("u",)
    return None


def _search_many(items: tuple, rows: tuple, col: int, per_match: int) -> list[list[int]] | None:
    """The hits of each of `items` through one hash index of `rows`; None when some value
    has no plain key (the caller then compares one by one)."""
    index: dict[object, list[int]] = {}
    for j, entry in enumerate(rows):
        for candidate in ((entry,) if col == 0 else ()) + (
                (entry[col],) if type(entry) is tuple and col < len(entry) else ()):
            k = _key(candidate)
            if k is None:
                if type(candidate) is float:
                    continue  # NaN matches nothing
                return None
            found = index.setdefault(k, [])
            if not found or found[-1] != j:
                found.append(j)
    out: list[list[int]] = []
    for item in items:
        k = _key(item)
        if k is None and not (type(item) is float):
            return None
        hits = index.get(k, []) if k is not None else []
        out.append(hits if per_match == 0 else hits[:per_match])
    return out


def _collect(hits: list[int], per_match: int, out: list[Value], one_empty: bool) -> None:
    """Append one search term's hits as OpenSCAD does for num_returns_per_match."""
    if per_match == 1:
        out.append(float(hits[0]) if hits else (() if one_empty else None))
        if out[-1] is None:
            out.pop()
    else:
        out.append(tuple(float(j) for j in hits))


def _find(pred: Callable[[int], bool], size: int, per_match: int) -> list[int]:
    hits: list[int] = []
    for j in range(size):
        if pred(j):
            hits.append(j)
            if per_match != 0 and len(hits) >= per_match:
                break
    return hits


def _first_character(text: str) -> str:
    """A search table entry's key: its first character ("" for none)."""
    if not utf8.has_raw_bytes(text):
        return text[:1]
    chars = utf8.characters(text)
    return chars[0] if chars else ""


def search(call: Call) -> Value:
    """`search(find, table[, num_returns_per_match[, index_col_num]])`, every form of 2021.01."""
    args = call.all_args()
    if len(args) < 2:
        call.argcount_warning("search")
        return UNDEF
    find, table = args[0], args[1]
    per_match = _as_unsigned(args[2]) if len(args) > 2 else 1
    col = _as_unsigned(args[3]) if len(args) > 3 else 0
    rows = table if isinstance(table, tuple) else ()
    out: list[Value] = []
    if _is_num(find):
        return tuple(float(j) for j in _scan(find, rows, col, per_match))
    if isinstance(find, str):
        if isinstance(table, str):
            letters = utf8.characters(table)
            for ch in utf8.characters(find):
                hits = _find(lambda j: letters[j] == ch, len(letters), per_match)
                _collect(hits, per_match, out, False)
            return tuple(out)
        for j, entry in enumerate(rows):
            if not isinstance(entry, tuple) or len(entry) <= col:
                call.warn(f"Invalid entry in search vector at index {j}, required number of values "
                          f"in the entry: {col + 1}. Invalid entry: {echo_repr(entry)}")
                return ()
        keys = [_first_character(str_text(entry[col])) for entry in rows]  # type: ignore[index]
        for ch in utf8.characters(find):
            hits = _find(lambda j: keys[j] == ch, len(rows), per_match)
            if not hits:
                call.warn(f'search term not found: "{ch}"')
            _collect(hits, per_match, out, False)
        return tuple(out)
    if isinstance(find, tuple):
        many = _search_many(find, rows, col, per_match) if len(find) > 1 else None
        for i, item in enumerate(find):
            hits = many[i] if many is not None else _scan(item, rows, col, per_match)
            _collect(hits, per_match, out, True)
        return tuple(out)
    return UNDEF


LIST_FUNCTIONS: dict[str, Callable[[Call], Value]] = {
    "min": _extreme("min", _less), "max": _extreme("max", lambda a, b: _less(b, a)),
    "norm": norm, "cross": cross, "len": len_, "concat": concat, "lookup": lookup,
    "str": str_, "chr": chr_, "ord": ord_, "search": search,
}
