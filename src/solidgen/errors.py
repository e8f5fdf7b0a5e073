"""The error hierarchy: every error solidgen raises derives from SolidgenError."""

from __future__ import annotations


class SolidgenError(Exception):
    """Root of every error solidgen raises on purpose."""


class InvalidArgument(SolidgenError, ValueError):
    """An argument is out of range or of the wrong kind; the message says what is right."""


class GeometryError(SolidgenError):
    """The kernel refused a geometry (a manifold3d status other than NoError, named)."""


class MissingDependency(SolidgenError, ImportError):
    """An optional dependency a feature needs is not installed."""


class FileFormatError(SolidgenError):
    """A model file is malformed: the message names the file, the place and the problem.

    Args:
        path: the file that was read.
        message: what was wrong, and what would be right.
        line: 1-based line number for text formats, when known.
        element: the element at fault (a face index, an XML tag, a byte offset).
    """

    def __init__(self, path: object, message: str, *, line: int | None = None,
                 element: str | None = None) -> None:
        self.path = str(path)
        self.line = line
        self.element = element
        self.reason = message
        where = self.path
        if line is not None:
            where += f":{line}"
        if element is not None:
            where += f" ({element})"
        super().__init__(f"{where}: {message}")


class GeometryWarning(UserWarning):
    """A soft problem OpenSCAD only warns about (in OpenSCAD's words); evaluation goes on."""


class GeometryErrorWarning(GeometryWarning):
    """A problem OpenSCAD prints as an ERROR while rendering and yet goes on (that object is empty)."""
