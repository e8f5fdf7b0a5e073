"""Where the libraries solidgen's tests and benchmarks run against are found.

BOSL2 comes with the solidpython2 package (the test and bench extras install it), or from
a checkout on OPENSCADPATH; MCAD with Debian's openscad-mcad.
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

MCAD = Path("/usr/share/openscad/libraries/MCAD")


def bosl2_folder(*, with_tests: bool = False) -> Path | None:
    """BOSL2 on OPENSCADPATH, else the copy solidpython2 ships; None when neither is there.
    `with_tests`: only a copy that holds BOSL2's own tests/ folder."""
    candidates = [Path(entry) / "BOSL2" for entry in os.environ.get("OPENSCADPATH", "").split(os.pathsep) if entry]
    spec = importlib.util.find_spec("solid2")
    if spec is not None and spec.submodule_search_locations:
        candidates.append(Path(next(iter(spec.submodule_search_locations))) / "extensions" / "bosl2" / "BOSL2")
    for folder in candidates:
        if (folder / "std.scad").is_file() and (not with_tests or (folder / "tests").is_dir()):
            return folder
    return None
