"""Run the real OpenSCAD on .scad snippets and read back what it wrote (OFF, SVG, CSG).

Results are cached on disk, keyed by the binary's version and the snippet's
text, so a rerun of the conformance suite does not start OpenSCAD again.
Several snippets can be run at once on a thread pool (`run_many`): each is
its own OpenSCAD process, so they use every core.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
import tempfile
from collections.abc import Iterable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

FORMATS = ("off", "svg", "csg", "echo")

# What OpenSCAD says instead of exporting an empty model.
_EMPTY = re.compile(r"Current top level object is (empty|not a [23]D object)")


class OpenSCADError(RuntimeError):
    """OpenSCAD exited non-zero or wrote no file."""


@dataclass(frozen=True)
class OffMesh:
    """An OFF file: vertices (n, 3) and polygon faces as OpenSCAD wrote them (6 digits)."""

    vertices: np.ndarray
    faces: list[list[int]]

    @property
    def n_vertices(self) -> int:
        return len(self.vertices)

    @property
    def distinct_vertices(self) -> np.ndarray:
        """The vertex positions once each: OpenSCAD's polygon soup can hold points a few ulps
        apart (a cap and the slice below it computed two ways) that print the same."""
        return np.unique(self.vertices, axis=0) if len(self.vertices) else self.vertices

    def triangles(self) -> np.ndarray:
        """Faces fanned into triangles (OpenSCAD's OFF faces are convex or triangles)."""
        tris = [(f[0], f[i], f[i + 1]) for f in self.faces for i in range(1, len(f) - 1)]
        return np.asarray(tris, dtype=np.int64).reshape(-1, 3)

    def volume(self) -> float:
        """Signed volume; positive for OpenSCAD's outward (counter-clockwise) faces."""
        v = self.vertices
        t = self.triangles()
        a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
        return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


@dataclass(frozen=True)
class SvgShape:
    """The outlines of an SVG export, in OpenSCAD's coordinates (SVG's y flipped back)."""

    outlines: list[np.ndarray]

    @property
    def n_vertices(self) -> int:
        return sum(len(p) for p in self.outlines)

    @property
    def vertices(self) -> np.ndarray:
        return np.concatenate(self.outlines) if self.outlines else np.zeros((0, 2))

    def area(self) -> float:
        """Area by the even-odd rule (holes subtract), as OpenSCAD fills its SVG."""
        import manifold3d as m3d

        if not self.outlines:
            return 0.0
        return float(m3d.CrossSection([np.ascontiguousarray(p) for p in self.outlines],
                                      m3d.FillRule.EvenOdd).area())


def parse_off(text: str) -> OffMesh:
    """An OFF file's vertices and faces; an empty model ("") is an empty mesh."""
    if not text.strip():
        return OffMesh(np.zeros((0, 3)), [])
    words = text.split()
    if not words or words[0] != "OFF":
        raise OpenSCADError(f"not an OFF file: {text[:40]!r}")
    nv, nf = int(words[1]), int(words[2])
    pos = 4
    verts = np.asarray(words[pos:pos + 3 * nv], dtype=np.float64).reshape(nv, 3)
    pos += 3 * nv
    faces = []
    for _ in range(nf):
        k = int(words[pos])
        faces.append([int(w) for w in words[pos + 1:pos + 1 + k]])
        pos += 1 + k
    return OffMesh(verts, faces)


_PATH_D = re.compile(r'<path d="([^"]*)"')


def parse_svg(text: str) -> SvgShape:
    outlines = []
    for d in _PATH_D.findall(text):
        for sub in d.split("z"):
            nums = re.findall(r"[-+0-9.eE]+,[-+0-9.eE]+", sub)
            if nums:
                pts = np.array([[float(x) for x in n.split(",")] for n in nums])
                pts[:, 1] = -pts[:, 1]
                outlines.append(pts)
    return SvgShape(outlines)


class OpenSCAD:
    """One OpenSCAD binary with a result cache directory."""

    def __init__(self, binary: str | os.PathLike, cache_dir: str | os.PathLike) -> None:
        self.binary = str(binary)
        self.cache_dir = Path(cache_dir)
        self.cache_dir.mkdir(parents=True, exist_ok=True)
        self.version = self._version()

    @classmethod
    def find(cls, cache_dir: str | os.PathLike) -> OpenSCAD | None:
        """The `openscad` on PATH (or $OPENSCAD), or None when there is none."""
        binary = os.environ.get("OPENSCAD") or shutil.which("openscad")
        return cls(binary, cache_dir) if binary else None

    def _version(self) -> str:
        proc = subprocess.run([self.binary, "--version"], capture_output=True, text=True, timeout=60)
        return (proc.stdout + proc.stderr).strip().splitlines()[-1]

    def _cache_path(self, source: str, fmt: str) -> Path:
        digest = hashlib.sha256(f"{self.version}\0{fmt}\0{source}".encode()).hexdigest()[:32]
        return self.cache_dir / f"{digest}.{fmt}"

    def run(self, source: str, fmt: str) -> str:
        """The text OpenSCAD exports for `source` as `fmt` ('off', 'svg', 'csg', 'echo'), cached.

        An empty model exports "" (OpenSCAD refuses to write a file for it).
        """
        if fmt not in FORMATS:
            raise ValueError(f"format must be one of {FORMATS}, got {fmt!r}")
        cached = self._cache_path(source, fmt)
        if cached.exists():
            return cached.read_text()
        with tempfile.TemporaryDirectory(prefix="scad-") as tmp:
            scad = Path(tmp) / "in.scad"
            out = Path(tmp) / f"out.{fmt}"
            scad.write_text(source)
            cmd = [self.binary, "-o", str(out), str(scad)]
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
            failed = proc.returncode != 0 or not out.exists()
            if failed and not _EMPTY.search(proc.stderr) and shutil.which("xvfb-run"):
                # Some builds need a display even for file exports.
                proc = subprocess.run(["xvfb-run", "-a", *cmd], capture_output=True, text=True, timeout=120)
                failed = proc.returncode != 0 or not out.exists()
            if failed and not _EMPTY.search(proc.stderr):
                raise OpenSCADError(f"openscad failed on:\n{source}\n{proc.stderr.strip()}")
            # An empty model has no file: OpenSCAD only says so.
            text = "" if failed else out.read_text()
        fd, tmp_name = tempfile.mkstemp(dir=self.cache_dir, suffix=".part")
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp_name, cached)
        return text

    def run_many(self, sources: Iterable[str], fmt: str, *, workers: int | None = None) -> dict[str, str]:
        """`run` over many snippets on a thread pool; {source: exported text}."""
        unique = list(dict.fromkeys(sources))
        workers = workers or max(2, os.cpu_count() or 2)
        with ThreadPoolExecutor(max_workers=workers) as pool:
            texts = list(pool.map(lambda s: self.run(s, fmt), unique))
        return dict(zip(unique, texts))

    def off(self, source: str) -> OffMesh:
        return parse_off(self.run(source, "off"))

    def svg(self, source: str) -> SvgShape:
        return parse_svg(self.run(source, "svg"))

    def csg(self, source: str) -> str:
        return self.run(source, "csg")

    def echo(self, source: str) -> list[str]:
        """The ECHO lines, without their "ECHO: " prefix."""
        return [line[6:] for line in self.run(source, "echo").splitlines() if line.startswith("ECHO: ")]


def point_set_distance(ours: np.ndarray, theirs: np.ndarray) -> float:
    """Largest distance from a point of either set to the nearest of the other (Hausdorff)."""
    ours = np.asarray(ours, dtype=np.float64)
    theirs = np.asarray(theirs, dtype=np.float64)
    if len(ours) == 0 or len(theirs) == 0:
        return 0.0 if len(ours) == len(theirs) else float("inf")
    return float(max(nearest_distances(ours, theirs).max(), nearest_distances(theirs, ours).max()))


def nearest_distances(a: np.ndarray, b: np.ndarray, chunk: int = 256) -> np.ndarray:
    """Distance from each point of `a` to its nearest point of `b` (chunked brute force)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if len(b) == 0:
        return np.full(len(a), np.inf)
    out = np.empty(len(a))
    for i in range(0, len(a), chunk):
        d = np.linalg.norm(a[i:i + chunk, None, :] - b[None, :, :], axis=2)
        out[i:i + chunk] = d.min(axis=1)
    return out
