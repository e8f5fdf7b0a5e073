"""`rands` as OpenSCAD 2021.01 computes it: libstdc++'s std::mt19937 and uniform_real_distribution.

A seed is hashed to 32 bits as OpenSCAD does (so 1.5 and 2^32 + 3 are seeds
too), all calls share one stream, and each number takes two 32-bit draws
(generate_canonical<double, 53>).
"""

from __future__ import annotations

import math
import sys
import time
from typing import TYPE_CHECKING

from solidgen.scad.values import UNDEF, Value

if TYPE_CHECKING:
    from solidgen.scad.functions import Call

__all__ = ["MT19937", "rands"]

_MASK = 0xFFFFFFFF
# numpy draws in bulk (0.3 us a number against 4 us here), for more numbers than this; importing it
# for a run that has not (an echo-only one: ~0.18 s) pays off only past about 45,000 numbers
_BULK, _BULK_WITH_IMPORT = 64, 40_000
_DOUBLE_MAX = 1.7976931348623157e308


class MT19937:
    """The 32-bit Mersenne Twister, seeded as `std::mt19937(seed)`."""

    __slots__ = ("_state", "_index")

    def __init__(self, seed: int) -> None:
        state = [seed & _MASK]
        for i in range(1, 624):
            prev = state[-1]
            state.append((1812433253 * (prev ^ (prev >> 30)) + i) & _MASK)
        self._state = state
        self._index = 624

    def _twist(self) -> None:
        mt = self._state
        for k in range(624):
            y = (mt[k] & 0x80000000) | (mt[(k + 1) % 624] & 0x7FFFFFFF)
            mt[k] = mt[(k + 397) % 624] ^ (y >> 1) ^ (0x9908B0DF if y & 1 else 0)
        self._index = 0

    def next_u32(self) -> int:
        """The next tempered 32-bit output."""
        if self._index >= 624:
            self._twist()
        y = self._state[self._index]
        self._index += 1
        y ^= y >> 11
        y ^= (y << 7) & 0x9D2C5680
        y ^= (y << 15) & 0xEFC60000
        return y ^ (y >> 18)

    def canonical(self) -> float:
        """libstdc++'s generate_canonical<double, 53>: two draws, low word first, in [0, 1)."""
        total = float(self.next_u32())
        total += float(self.next_u32()) * 4294967296.0
        value = total / 18446744073709551616.0
        return value if value < 1.0 else math.nextafter(1.0, 0.0)

    def uniform(self, low: float, high: float) -> float:
        """std::uniform_real_distribution<double>(low, high) drawn once."""
        return self.canonical() * (high - low) + low

    def uniforms(self, low: float, high: float, n: int) -> tuple[float, ...]:
        """`uniform(low, high)` drawn n times, the same numbers computed in bulk: numpy's
        MT19937 takes over this state for the 2n draws (the same generator), and the
        arithmetic of `canonical` and `uniform` runs elementwise in float64."""
        import numpy as np

        generator = np.random.MT19937(0)
        generator.state = {"bit_generator": "MT19937",
                           "state": {"key": np.array(self._state, dtype=np.uint32), "pos": self._index}}
        raw = generator.random_raw(2 * n)
        state = generator.state["state"]
        self._state, self._index = state["key"].tolist(), int(state["pos"])
        total = raw[0::2].astype(np.float64)
        total += raw[1::2].astype(np.float64) * 4294967296.0
        value = total / 18446744073709551616.0
        value[value >= 1.0] = math.nextafter(1.0, 0.0)
        return tuple((value * (high - low) + low).tolist())


_MODULUS = (1 << 31) - 1


def hash_seed(x: float) -> int:
    """OpenSCAD's seed for `rands`: its hash_floating_point (Python's float hash modulo 2^31 - 1)
    cast to a 32-bit unsigned integer. Whole numbers below 2^31 - 1 hash to themselves."""
    if math.isnan(x):
        return 0
    if math.isinf(x):
        return 314159 if x > 0 else -314159 & _MASK
    numerator, denominator = abs(x).as_integer_ratio()
    residue = numerator * pow(denominator, -1, _MODULUS) % _MODULUS
    return (-residue if x < 0 else residue) & _MASK


# OpenSCAD 2021.01 draws every rands() from one generator; a seed only re-seeds it.
_stream = MT19937(int(time.time()))


def _is_num(v: Value) -> bool:
    return isinstance(v, float) and not isinstance(v, bool)


def rands(call: Call) -> Value:
    """`rands(min, max, count[, seed])`: a vector of uniform numbers in [min, max)."""
    args = call.all_args()
    if len(args) not in (3, 4):
        call.argcount_warning("rands")
        return UNDEF
    low = args[0]  # each argument is read only when needed, as OpenSCAD does
    if not _is_num(low):
        return UNDEF
    if math.isinf(low) or math.isnan(low):
        call.warn("rands() range min cannot be infinite")
        low = -_DOUBLE_MAX / 2
        call.log(f"resetting to {low:f}")
    high = args[1]
    if not _is_num(high):
        return UNDEF
    if math.isinf(high) or math.isnan(high):
        call.warn("rands() range max cannot be infinite")
        high = _DOUBLE_MAX / 2
        call.log(f"resetting to {high:f}")
    if high < low:
        low, high = high, low
    count = args[2]
    if not _is_num(count):
        return UNDEF
    n = abs(count)
    if math.isinf(n) or math.isnan(n):
        call.warn("rands() cannot create an infinite number of results")
        call.log("resetting number of results to 1")
        n = 1.0
    global _stream
    if len(args) == 4:
        if not _is_num(args[3]):
            return UNDEF
        _stream = MT19937(hash_seed(args[3]))
    rng = _stream
    if low == high:
        return (low,) * int(n)
    if int(n) > (_BULK if "numpy" in sys.modules else _BULK_WITH_IMPORT):
        return rng.uniforms(low, high, int(n))
    return tuple(rng.uniform(low, high) for _ in range(int(n)))


