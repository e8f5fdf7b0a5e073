"""Suite-wide hooks."""

import gc
import os
import shutil
import tempfile

_OWN_CACHE: list[str] = []


def pytest_configure(config):
    """The parse and code caches in a folder of the run's own (the tests never fill the user's),
    unless SOLIDGEN_CACHE_DIR names one already; subprocesses inherit it."""
    if "SOLIDGEN_CACHE_DIR" not in os.environ:
        _OWN_CACHE.append(tempfile.mkdtemp(prefix="solidgen-test-cache-"))
        os.environ["SOLIDGEN_CACHE_DIR"] = _OWN_CACHE[0]


def pytest_sessionfinish(session, exitstatus):
    """Free cached kernel objects before exit, so nanobind's leak check at shutdown stays quiet."""
    from solidgen.csg.evaluate import CACHE

    CACHE.clear()
    gc.collect()


def pytest_unconfigure(config):
    for folder in _OWN_CACHE:
        shutil.rmtree(folder, ignore_errors=True)
