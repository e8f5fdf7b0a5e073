"""The preview fast path's process settings: one OpenBLAS thread unless the user chose, glibc's malloc kept."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from solidgen.cli import entry


@pytest.fixture
def no_thread_choice(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in entry._BLAS_THREAD_VARIABLES:
        monkeypatch.delenv(name, raising=False)


def test_one_blas_thread_by_default(no_thread_choice: None) -> None:
    entry.one_blas_thread()
    assert os.environ["OPENBLAS_NUM_THREADS"] == "1"


@pytest.mark.parametrize("name", ["OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "GOTO_NUM_THREADS"])
def test_a_users_thread_count_is_kept(no_thread_choice: None, monkeypatch: pytest.MonkeyPatch, name: str) -> None:
    monkeypatch.setenv(name, "3")
    entry.one_blas_thread()
    assert os.environ[name] == "3"
    assert os.environ.get("OPENBLAS_NUM_THREADS", "3") == "3"


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="counts threads through /proc")
def test_a_preview_process_runs_no_blas_threads(tmp_path: Path) -> None:
    """After the cast (its bands' threads joined), only the main thread is left: no OpenBLAS workers
    were started (on a machine of one core there would be none anyway)."""
    model = tmp_path / "ball.scad"
    model.write_text("sphere(5, $fn=24);\n")
    code = ("import os, sys\nfrom solidgen.cli.entry import main\n"
            f"sys.argv = ['solidgen', 'render', {str(model)!r}, '--preview', '--imgsize', '640,480', "
            f"'-o', {str(tmp_path / 'ball.png')!r}]\n"
            "main()\n"
            "import time\n"
            "for _ in range(200):  # a joined thread may take a moment to leave /proc\n"
            "    if len(os.listdir('/proc/self/task')) == 1:\n"
            "        break\n"
            "    time.sleep(0.01)\n"
            "print(os.environ['OPENBLAS_NUM_THREADS'], len(os.listdir('/proc/self/task')))\n")
    env = {k: v for k, v in os.environ.items() if k not in entry._BLAS_THREAD_VARIABLES}
    done = subprocess.run([sys.executable, "-c", code], check=False, capture_output=True, text=True, timeout=120,
                          env=env)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["1", "1"]
    assert (tmp_path / "ball.png").stat().st_size > 0
