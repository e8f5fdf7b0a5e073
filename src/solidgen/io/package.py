"""Zip packages and XML documents inside model files (3MF, AMF), their failures as FileFormatError."""

from __future__ import annotations

import io
import os
import xml.etree.ElementTree as ET
import zipfile
import zlib

from solidgen.errors import FileFormatError

_ZIP_ERRORS = (zipfile.BadZipFile, zipfile.LargeZipFile, zlib.error, NotImplementedError, OSError,
               EOFError, ValueError, KeyError)


def open_zip(data: bytes, path: str | os.PathLike, what: str) -> zipfile.ZipFile:
    """The zip archive `data`; `what` says what it should be, for the message ("3MF is a zip package")."""
    try:
        return zipfile.ZipFile(io.BytesIO(data))
    except _ZIP_ERRORS as e:
        raise FileFormatError(path, f"not a readable zip archive ({what}): {e}") from None


def read_member(package: zipfile.ZipFile, name: str, path: str | os.PathLike) -> bytes:
    """One member's bytes; a corrupt member is a FileFormatError naming it."""
    try:
        return package.read(name)
    except _ZIP_ERRORS as e:
        raise FileFormatError(path, f"cannot unpack {name!r} from the zip archive: {e}", element=name) from None


def parse_xml(data: bytes, path: str | os.PathLike, member: str | None = None) -> ET.Element:
    """The document's root element.

    Raises:
        FileFormatError: at the XML error's line of the file, or, for a document
            inside a zip, naming the member, line and column.
    """
    try:
        return ET.fromstring(data)
    except ET.ParseError as e:
        line, column = e.position
        if member is None:
            raise FileFormatError(path, f"bad XML: {e}", line=line) from None
        raise FileFormatError(path, f"bad XML: {e}",
                              element=f"{member}, line {line}, column {column}") from None
    except (LookupError, ValueError) as e:
        raise FileFormatError(path, f"bad XML: {e}", element=member) from None
