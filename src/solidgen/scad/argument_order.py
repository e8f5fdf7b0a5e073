"""Which of a call's arguments OpenSCAD 2021.01 evaluates, in what order, and what it warns of first.

OpenSCAD matches a call's arguments to parameters (EvalContext::resolveArguments)
before it evaluates any of them: in the order written, a positional argument
takes the next parameter's name and a named one its own, a later one replacing
the expression of an earlier one of the same name. The matches go into a
`std::unordered_map<std::string, Expression*>`, which OpenSCAD then walks to
evaluate them. So the evaluation order is the iteration order of libstdc++'s
hash table: keys hashed by `_Hash_bytes` (MurmurHash64A, seed 0xc70f6907), 13
buckets at the first insertion and the prime rehash policy past that, each new
key put at the front of its bucket's run, or at the front of the list when its
bucket is empty. Mostly the reverse of the order written, but not always.

An argument whose match was replaced, and a positional argument with no
parameter left, is never evaluated. The warnings of matching come before any
argument is evaluated.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

__all__ = ["ASSERT_PARAMETERS", "Matching", "match", "string_hash", "iteration_order"]

# assert()'s parameters; OpenSCAD evaluates those given in this order, not the map's
ASSERT_PARAMETERS = ("condition", "message")

_MASK = (1 << 64) - 1
_MUL = (0xC6A4A793 << 32) + 0x5BD1E995
_SEED = 0xC70F6907

# _Prime_rehash_policy: the small sizes, then primes from 17 on (the table libstdc++ searches)
_FAST_BUCKETS = (2, 2, 2, 3, 5, 5, 7, 7, 11, 11, 11, 11, 13, 13)
_PRIMES = (17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97, 103, 109, 113,
           127, 137, 139, 149, 157, 167, 179, 193, 199, 211, 227, 241, 257, 277, 293, 313, 337, 359, 383,
           409, 439, 467, 503, 541, 577, 619, 661, 709, 761, 823, 887, 953, 1031, 1109, 1193, 1289, 1381,
           1493, 1613, 1741, 1879, 2029, 2179, 2357, 2549, 2753, 2971, 3209, 3469, 3739, 4027, 4349, 4703,
           5087, 5503, 5953, 6427, 6949, 7517, 8123, 8783, 9497, 10273, 11113, 12011, 12983, 14033, 15173,
           16411, 17749, 19183, 20753, 22447, 24281, 26267, 28411, 30727, 33223, 35933, 38873, 42043, 45481,
           49201, 53201, 57557, 62233, 67307, 72817, 78779, 85229, 92203, 99733, 107897, 116731, 126271)


def _shift_mix(v: int) -> int:
    return v ^ (v >> 47)


def string_hash(key: str) -> int:
    """std::hash<std::string> of libstdc++ on a 64-bit machine (_Hash_bytes)."""
    data = key.encode("utf-8", "surrogateescape")
    n = len(data)
    h = _SEED ^ (n * _MUL & _MASK)
    whole = n & ~7
    for i in range(0, whole, 8):
        word = _shift_mix(int.from_bytes(data[i:i + 8], "little") * _MUL & _MASK) * _MUL & _MASK
        h = (h ^ word) * _MUL & _MASK
    if n & 7:
        h = (h ^ int.from_bytes(data[whole:], "little")) * _MUL & _MASK
    return _shift_mix(_shift_mix(h) * _MUL & _MASK)


class _HashTable:
    """The node order of a libstdc++ unordered_map with unique string keys, as keys are inserted."""

    def __init__(self) -> None:
        self.nodes: list[str] = []  # the singly linked list, from begin()
        self.hashes: dict[str, int] = {}
        self.bucket_count = 1
        self.next_resize = 0
        self.before: dict[int, str | None] = {}  # bucket -> the node before its run (None: before begin)

    def _next_buckets(self, n: int) -> int:
        if n < len(_FAST_BUCKETS):
            if n == 0:
                return 1
            self.next_resize = _FAST_BUCKETS[n]
            return _FAST_BUCKETS[n]
        for prime in _PRIMES:
            if prime >= n:
                self.next_resize = prime
                return prime
        raise ValueError(f"{n} buckets: past the table this model holds")

    def _bucket(self, key: str) -> int:
        return self.hashes[key] % self.bucket_count

    def _insert_after(self, before: str | None, key: str) -> None:
        self.nodes.insert(0 if before is None else self.nodes.index(before) + 1, key)

    def _rehash(self, count: int) -> None:
        old, self.nodes, self.before, self.bucket_count = self.nodes, [], {}, count
        begin_bucket = 0
        for key in old:
            bucket = self._bucket(key)
            if bucket in self.before:
                self._insert_after(self.before[bucket], key)
                continue
            self.nodes.insert(0, key)
            self.before[bucket] = None
            if len(self.nodes) > 1:
                self.before[begin_bucket] = key
            begin_bucket = bucket

    def insert(self, key: str) -> None:
        if key in self.hashes:
            return
        self.hashes[key] = string_hash(key)
        size = len(self.nodes)
        if size + 1 > self.next_resize:  # _M_need_rehash, max load factor 1
            wanted = max(size + 1, 0 if self.next_resize else 11)
            if wanted >= self.bucket_count:
                self._rehash(self._next_buckets(max(math.floor(wanted) + 1, self.bucket_count * 2)))
            else:
                self.next_resize = self.bucket_count
        bucket = self._bucket(key)
        if bucket in self.before:
            self._insert_after(self.before[bucket], key)
            return
        if self.nodes:
            self.before[self._bucket(self.nodes[0])] = key
        self.nodes.insert(0, key)
        self.before[bucket] = None


def iteration_order(keys: Sequence[str]) -> list[str]:
    """The order an unordered_map<string, ...> walks `keys`, inserted in this order (repeats ignored)."""
    table = _HashTable()
    for key in keys:
        table.insert(key)
    return table.nodes


@dataclass(frozen=True)
class Matching:
    """A call's arguments matched to parameters: `evaluate` holds (parameter or `$` name, index of the
    argument written that gives it) in the order OpenSCAD evaluates them; `warnings` what it says
    first, in order."""

    evaluate: tuple[tuple[str, int], ...]
    warnings: tuple[str, ...]
    surplus: bool  # some positional argument found no parameter


@lru_cache(maxsize=4096)
def match(written: tuple[str | None, ...], positional: tuple[str, ...], known: frozenset[str] | None = None,
          quiet: bool = False) -> Matching:
    """Match arguments named `written` (None: positional) to the parameters `positional`, as
    resolveArguments does. `known` is every name a parameter has (None: just `positional`);
    `quiet` leaves out the warnings a tail call bound before, or a call with checks off, leaves out
    (but not "supplied more than once", which OpenSCAD always gives)."""
    known = frozenset(positional) if known is None else known
    warnings: list[str] = []
    chosen: dict[str, int] = {}
    keys: list[str] = []
    taken = 0
    surplus = False
    for index, name in enumerate(written):
        if name is not None:
            if not quiet and name[0] != "$" and name not in known:
                warnings.append(f"variable {name} not specified as parameter")
            if name in chosen:
                warnings.append(f"argument {name} supplied more than once")
        elif taken < len(positional):
            name = positional[taken]
            taken += 1
        else:
            if not quiet and not surplus:
                warnings.append("Too many unnamed arguments supplied")
            surplus = True
            continue
        if name not in chosen:
            keys.append(name)
        chosen[name] = index
    return Matching(tuple((key, chosen[key]) for key in iteration_order(keys)), tuple(warnings), surplus)
