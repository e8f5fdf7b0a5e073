"""Font lookup for text(): a fontconfig pattern ("Liberation Sans:style=Bold") to a font file.

Uses the `fc-match` command where it exists (as OpenSCAD uses fontconfig), else a scan of
the usual font folders; a font that is not installed falls back to a sans font, with a warning.
"""

from __future__ import annotations

import functools
import os
import shutil
import subprocess
import warnings
from dataclasses import dataclass
from pathlib import Path

from solidgen.errors import GeometryWarning, InvalidArgument

DEFAULT_FONT = "Liberation Sans"
_FALLBACK_FAMILIES = ("Liberation Sans", "DejaVu Sans", "Arial", "Helvetica", "FreeSans")
_FONT_DIRS = ("/usr/share/fonts", "/usr/local/share/fonts", "~/.fonts", "~/.local/share/fonts",
              "/Library/Fonts", "/System/Library/Fonts", "C:/Windows/Fonts")
_FONT_SUFFIXES = (".ttf", ".otf", ".ttc", ".otc", ".pfb")


@dataclass(frozen=True)
class FontFile:
    """A resolved font: the file, the face inside it, and the family and style found."""

    path: str
    index: int
    family: str
    style: str


def parse_font_spec(spec: str) -> tuple[str, str]:
    """Family and style of a fontconfig-like spec: "Family:style=Bold" -> ("Family", "Bold")."""
    family, _, rest = spec.partition(":")
    style = ""
    for prop in rest.split(":"):
        key, _, value = prop.partition("=")
        if key.strip().lower() == "style":
            style = value.strip()
    return family.strip(), style


def find_font(font: str | None = None) -> FontFile:
    """The font file for `font` (OpenSCAD's spec; None means Liberation Sans).

    Warns with GeometryWarning, naming the font actually used, when the requested family
    is not installed and another is used in its place.

    Raises:
        InvalidArgument: if no usable font is installed at all.
    """
    spec = font if font else DEFAULT_FONT
    family, style = parse_font_spec(spec)
    found = _fc_match(spec) if shutil.which("fc-match") else None
    if found is None or not _same_family(found, family):
        found = _scan_match(family, style) or found
    if found is not None and _same_family(found, family):
        return found
    fallback = found or _first_fallback()
    if fallback is None:
        raise InvalidArgument(f"text(): no font found for {spec!r}, and no fallback font is "
                              "installed; install one (e.g. fonts-liberation) or pass font=")
    warnings.warn(f"Can't find font {spec!r}; using {fallback.family!r} "
                  f"({fallback.style}) from {fallback.path} instead", GeometryWarning, stacklevel=3)
    return fallback


def _same_family(found: FontFile, family: str) -> bool:
    wanted = family.lower()
    return not wanted or any(f.strip().lower() == wanted for f in found.family.split(","))


@functools.lru_cache(maxsize=256)
def _fc_match(spec: str) -> FontFile | None:
    try:
        out = subprocess.run(["fc-match", "--format=%{file}\n%{index}\n%{family}\n%{style}", spec],
                             capture_output=True, text=True, timeout=20, check=False).stdout
    except (OSError, subprocess.SubprocessError):
        return None
    lines = out.split("\n")
    if len(lines) < 4 or not lines[0] or not os.path.exists(lines[0]):
        return None
    index = int(lines[1]) if lines[1].strip().isdigit() else 0
    return FontFile(lines[0], index, lines[2], lines[3].split(",")[0])


@functools.lru_cache(maxsize=1)
def _installed_fonts() -> tuple[FontFile, ...]:
    """Every font face in the usual folders, read with FreeType (no fontconfig needed)."""
    import freetype

    faces: list[FontFile] = []
    for folder in _FONT_DIRS:
        root = Path(folder).expanduser()
        if not root.is_dir():
            continue
        for path in sorted(root.rglob("*")):
            if path.suffix.lower() not in _FONT_SUFFIXES:
                continue
            try:
                face = freetype.Face(str(path))
            except (freetype.FT_Exception, OSError):
                continue
            family = (face.family_name or b"").decode("utf-8", "replace")
            style = (face.style_name or b"").decode("utf-8", "replace")
            faces.append(FontFile(str(path), 0, family, style))
    return tuple(faces)


def _scan_match(family: str, style: str) -> FontFile | None:
    wanted_style = (style or "Regular").lower()
    candidates = [f for f in _installed_fonts() if f.family.lower() == family.lower()]
    for f in candidates:
        if f.style.lower() == wanted_style or (not style and f.style.lower() in ("regular", "book")):
            return f
    return candidates[0] if candidates else None


def _first_fallback() -> FontFile | None:
    for family in _FALLBACK_FAMILIES:
        found = _scan_match(family, "")
        if found is not None:
            return found
    fonts = _installed_fonts()
    return fonts[0] if fonts else None
