"""Suite-wide hooks."""

import gc


def pytest_sessionfinish(session, exitstatus):
    """Free cached kernel objects before exit, so nanobind's leak check at shutdown stays quiet."""
    from solidgen.csg.evaluate import CACHE

    CACHE.clear()
    gc.collect()
