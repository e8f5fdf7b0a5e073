"""Atomic writes: a failure at any step leaves the old file as it was and no temp file behind."""

import os

import pytest

import solidgen.io.stl
from solidgen.errors import InvalidArgument
from solidgen.io import save
from solidgen.io.atomic import atomic_open, atomic_write


def test_write_creates_and_replaces(tmp_path):
    target = tmp_path / "out.txt"
    atomic_write(target, "first")
    atomic_write(target, b"second")
    assert target.read_bytes() == b"second"
    assert os.listdir(tmp_path) == ["out.txt"]


def test_text_mode_writes_utf8(tmp_path):
    with atomic_open(tmp_path / "out.txt", "w") as handle:
        handle.write("µm\n")
    assert (tmp_path / "out.txt").read_bytes() == "µm\n".encode()


def test_exception_mid_write_keeps_the_old_file(tmp_path):
    target = tmp_path / "model.stl"
    target.write_bytes(b"good")
    with pytest.raises(RuntimeError, match="disk on fire"), atomic_open(target, "wb") as handle:
        handle.write(b"half a fi")
        raise RuntimeError("disk on fire")
    assert target.read_bytes() == b"good"
    assert os.listdir(tmp_path) == ["model.stl"]


def test_failing_encoder_keeps_the_old_file(tmp_path, monkeypatch, solid):
    target = tmp_path / "model.stl"
    target.write_bytes(b"good")

    def broken(mesh, *, ascii=False, name="x"):
        raise MemoryError("encoder failed")

    monkeypatch.setattr(solidgen.io.stl, "encode", broken)
    with pytest.raises(MemoryError):
        save(solid, target)
    assert target.read_bytes() == b"good"
    assert os.listdir(tmp_path) == ["model.stl"]


@pytest.mark.parametrize("step", ["fsync", "replace"])
def test_failing_fsync_or_rename_keeps_the_old_file(tmp_path, monkeypatch, solid, step):
    target = tmp_path / "model.ply"
    target.write_bytes(b"good")

    def fail(*args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, step, fail)
    with pytest.raises(OSError, match="No space left"):
        save(solid, target)
    monkeypatch.undo()
    assert target.read_bytes() == b"good"
    assert os.listdir(tmp_path) == ["model.ply"]


def test_keeps_permissions_of_the_file_it_replaces(tmp_path):
    target = tmp_path / "shared.txt"
    target.write_text("old")
    target.chmod(0o640)
    atomic_write(target, "new")
    assert target.stat().st_mode & 0o777 == 0o640


def test_new_file_gets_umask_permissions(tmp_path):
    umask = os.umask(0o022)
    try:
        atomic_write(tmp_path / "new.txt", "x")
    finally:
        os.umask(umask)
    assert (tmp_path / "new.txt").stat().st_mode & 0o777 == 0o644


def test_missing_folder_and_bad_mode(tmp_path):
    with pytest.raises(InvalidArgument, match="does not exist"):
        atomic_write(tmp_path / "no" / "such" / "out.stl", b"x")
    with pytest.raises(InvalidArgument, match="mode"), atomic_open(tmp_path / "out.txt", "a"):
        pass


@pytest.mark.parametrize("durable", [True, False])
def test_durable_write_syncs_and_a_quick_one_does_not(tmp_path, monkeypatch, durable):
    target = tmp_path / "preview.png"
    target.write_bytes(b"old")
    synced = []
    real_fsync = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: synced.append(fd) or real_fsync(fd))
    atomic_write(target, b"new", durable=durable)
    assert target.read_bytes() == b"new"
    assert os.listdir(tmp_path) == ["preview.png"]
    assert len(synced) == (2 if durable else 0)  # the file, then its folder
