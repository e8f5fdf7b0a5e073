"""The evaluator's limits, where OpenSCAD 2021.01 stops a run (shared by expressions and compiled)."""

MAX_DEPTH = 3000            # nested user module/function calls before "Recursion detected"
MAX_TAIL_CALLS = 1_000_000  # tail-recursive iterations of one call
MAX_RANGE = 999_999         # elements one range may expand to (openscad 2021.01 refuses 1,000,000)
MAX_TRACE = 5               # calls an ERROR's TRACE lines name
MAX_LOOP = 1_000_000        # iterations of one C-style list-comprehension for
