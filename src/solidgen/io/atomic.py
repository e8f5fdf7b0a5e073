"""Atomic file writes: a temp file beside the target, fsync, then one os.replace.

A failed write never leaves a half-written file and never touches a good one.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from solidgen.errors import InvalidArgument

_MODES = ("w", "wt", "wb")


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike, mode: str = "wb", *, durable: bool = True) -> Iterator[IO]:
    """Open a temp file that replaces `path` when the block ends without an exception.

    On any exception (KeyboardInterrupt included) the temp file is removed and an
    existing `path` is left as it was.

    Args:
        path: the file to create or replace.
        mode: "wb" for bytes, "w" or "wt" for UTF-8 text.
        durable: fsync the file and its folder, so that the new content survives a crash of the
            machine; False for a file that is cheap to make again (a preview picture): still
            atomic, and the two fsyncs' milliseconds sooner.

    Raises:
        InvalidArgument: for another mode, or when the folder does not exist.
    """
    if mode not in _MODES:
        raise InvalidArgument(f"atomic_open mode must be one of {', '.join(_MODES)}, got {mode!r}")
    target = Path(path)
    folder = target.parent
    if not folder.is_dir():
        raise InvalidArgument(f"cannot write {target}: folder {folder} does not exist")
    fd, temp = _temp_file(target)
    done = False
    try:
        text = {} if "b" in mode else {"encoding": "utf-8", "newline": ""}
        with os.fdopen(fd, mode, **text) as handle:
            yield handle
            handle.flush()
            if durable:
                os.fsync(handle.fileno())
        os.chmod(temp, _mode_for(target))
        os.replace(temp, target)
        done = True
    finally:
        if not done:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(temp)
    if durable:
        _sync_folder(folder)


def atomic_write(path: str | os.PathLike, data: bytes | str, *, durable: bool = True) -> None:
    """Write `data` (str as UTF-8) to `path` atomically (`durable` as for `atomic_open`)."""
    payload = data.encode("utf-8") if isinstance(data, str) else data
    with atomic_open(path, "wb", durable=durable) as handle:
        handle.write(payload)


def _temp_file(target: Path) -> tuple[int, str]:
    """A new file beside `target`, open for writing, private until renamed (tempfile.mkstemp's
    O_EXCL with a random name, without tempfile's import, a noticeable part of a preview's start-up)."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0)
    for _ in range(100):
        temp = os.path.join(target.parent, f".{target.name}.{os.urandom(6).hex()}.tmp")
        try:
            return os.open(temp, flags, 0o600), temp
        except FileExistsError:
            continue
    raise FileExistsError(f"no unused temporary name beside {target}")


def _mode_for(target: Path) -> int:
    """Keep an existing file's permissions; a new file gets the usual 0o666 less the umask."""
    try:
        return target.stat().st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def _sync_folder(folder: Path) -> None:
    """Make the rename itself durable where the platform allows it (POSIX)."""
    if not hasattr(os, "O_DIRECTORY"):
        return
    fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    try:
        with contextlib.suppress(OSError):  # some filesystems refuse fsync on a folder
            os.fsync(fd)
    finally:
        os.close(fd)
