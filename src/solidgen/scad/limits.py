"""The evaluator's limits, where OpenSCAD 2021.01 stops a run (shared by expressions and compiled)."""

# openscad 2021.01 stops a recursion when its 8 MiB stack runs low, so its depth depends on what
# each level's frames hold; measured with the default stack, it runs
# `function f(n) = n == 0 ? 0 : 1 + f(n - 1);` to f(8595) (8596 nested calls) and stops at f(8596),
# and `module m(n) { if (n > 0) m(n - 1); }` to m(3461) (3462 nested calls), stopping at m(3462).
# Those are the limits here; solidgen's own stack (scad.evaluator's big-stack thread) holds them.
MAX_DEPTH = 8596            # nested user function calls (with the modules around them) before "Recursion detected"
MAX_MODULE_DEPTH = 3462     # nested user module calls before "Recursion detected calling module"
MAX_TAIL_CALLS = 1_000_000  # tail-recursive iterations of one call
MAX_RANGE = 999_999         # elements one range may expand to (openscad 2021.01 refuses 1,000,000)
MAX_TRACE = 12              # calls an ERROR's TRACE lines name (openscad's traceDepth; a line said five
                            # times in a row is not printed again, so a plain recursion shows five)
MAX_LOOP = 1_000_000        # iterations of one C-style list-comprehension for
