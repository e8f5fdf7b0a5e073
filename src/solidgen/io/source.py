"""Reading a model file's bytes, with the errors every reader shares (missing, empty)."""

from __future__ import annotations

import os
from pathlib import Path

from solidgen.errors import FileFormatError


def read_input(path: str | os.PathLike) -> bytes:
    """The whole file as bytes.

    Raises:
        FileFormatError: if the file is missing, unreadable, a folder, or empty.
    """
    try:
        data = Path(path).read_bytes()
    except FileNotFoundError:
        raise FileFormatError(path, "no such file") from None
    except IsADirectoryError:
        raise FileFormatError(path, "is a folder, not a model file") from None
    except OSError as e:
        raise FileFormatError(path, f"cannot be read: {e.strerror or e}") from None
    if not data or data.isspace():
        raise FileFormatError(path, "the file is empty")
    return data


def file_timestamp(path: str | os.PathLike) -> int:
    """The file's modification time in whole seconds (OpenSCAD's `timestamp` argument), 0 if missing."""
    try:
        return int(os.stat(path).st_mtime)
    except OSError:
        return 0
