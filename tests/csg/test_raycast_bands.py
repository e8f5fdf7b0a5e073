"""Bands of rows cast side by side: results in band order, a band's error raised to the caller, and the
picture the same as one cast in one piece."""

from __future__ import annotations

import importlib
import threading

import numpy as np
import pytest

import solidgen as sg

bands = importlib.import_module("solidgen.csg.raycast.preview")


def test_results_come_in_job_order_from_their_own_threads() -> None:
    names = bands._side_by_side([lambda k=k: (k, threading.current_thread().name) for k in range(3)])
    assert [k for k, _ in names] == [0, 1, 2]
    assert names[0][1] == threading.current_thread().name  # the first band runs on the calling thread
    assert len({name for _, name in names}) == 3


@pytest.mark.parametrize("failing", [0, 2])
def test_a_bands_error_reaches_the_caller(failing: int) -> None:
    done = []

    def job(k: int) -> int:
        if k == failing:
            raise ValueError(f"band {k} failed")
        done.append(k)
        return k

    with pytest.raises(ValueError, match=f"band {failing} failed"):
        bands._side_by_side([lambda k=k: job(k) for k in range(3)])
    assert sorted(done) == [k for k in range(3) if k != failing]  # the other bands ran to their end


def test_banded_picture_is_the_one_piece_picture(monkeypatch: pytest.MonkeyPatch) -> None:
    model = sg.union(*[sg.sphere(4, fn=24).translate([9 * i, 0, 0]) for i in range(4)]) - sg.cube(30)
    monkeypatch.setattr(bands, "_band_count", lambda rays, numba: 3)
    banded = sg.preview(model, width=320, height=240)
    monkeypatch.setattr(bands, "_band_count", lambda rays, numba: 1)
    whole = sg.preview(model, width=320, height=240)
    assert (np.abs(banded.astype(int) - whole).sum(axis=2) > 0).sum() == 0
    assert (np.abs(whole.astype(int) - whole[0, 0]).sum(axis=2) > 30).mean() > 0.05  # the model shows
