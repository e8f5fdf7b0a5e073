"""blake2b, the digest of cache keys and node fingerprints.

`hashlib` starts OpenSSL's hashes when imported (4 to 5 ms of every process that
reads a library or previews a tree); CPython's private `_blake2` is the same
function without them.
"""

try:
    from _blake2 import blake2b
except ImportError:  # a Python without CPython's private module
    from hashlib import blake2b

__all__ = ["blake2b"]
