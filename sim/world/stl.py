"""STL mesh reader (ASCII and binary), as CyberSim writes its static scenes (SPEC §5, metres).

The result is a plain ``(n, 3, 3)`` float array of triangles (triangle, vertex, xyz). Normals stored in
the file are ignored: CyberSim's are not unit length, and the winding order is what defines the outward
side, so :func:`facet_normals` recomputes them from the vertices.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from hillclimb.errors import WorldError

_BINARY_HEADER = 80
_BINARY_FACET = 50  # 12 float32 + uint16 attribute byte count


def read_stl(path: str | Path) -> np.ndarray:
    """Read an STL file into an ``(n, 3, 3)`` float64 array of triangles.

    :raises WorldError: the file is missing, empty, truncated or not STL; names the line (ASCII) or the
        facet (binary) where reading stopped.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise WorldError(f"cannot read STL file: {exc.strerror}", file=path) from None
    if _looks_binary(data):
        return _read_binary(data, path)
    return _read_ascii(data, path)


def _looks_binary(data: bytes) -> bool:
    # ASCII files may not start with "solid" and binary ones may; the size rule decides.
    if len(data) < _BINARY_HEADER + 4:
        return False
    (count,) = struct.unpack_from("<I", data, _BINARY_HEADER)
    if len(data) == _BINARY_HEADER + 4 + _BINARY_FACET * count:
        return True
    return not data.lstrip()[:5].lower().startswith(b"solid")


def _read_binary(data: bytes, path: Path) -> np.ndarray:
    (count,) = struct.unpack_from("<I", data, _BINARY_HEADER)
    expected = _BINARY_HEADER + 4 + _BINARY_FACET * count
    if len(data) < expected:
        complete = (len(data) - _BINARY_HEADER - 4) // _BINARY_FACET
        raise WorldError(
            f"binary STL truncated: header announces {count} facets, facet {complete + 1} is "
            f"incomplete ({len(data)} of {expected} bytes)",
            file=path,
            field="facets",
        )
    record = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    facets = np.frombuffer(data, dtype=record, count=count, offset=_BINARY_HEADER + 4)
    tris = facets["v"].astype(np.float64)
    if not np.all(np.isfinite(tris)):
        bad = int(np.argwhere(~np.isfinite(tris).all(axis=(1, 2)))[0, 0])
        raise WorldError(f"binary STL facet {bad + 1} has a non-finite vertex", file=path, field="facets")
    return tris


def _read_ascii(data: bytes, path: Path) -> np.ndarray:
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise WorldError("not an STL file: neither binary STL nor ASCII text", file=path, line=line) from None
    vertices: list[tuple[float, float, float]] = []
    expect = "solid"
    in_facet = 0
    for lineno, raw in enumerate(text.splitlines(), start=1):
        words = raw.split()
        if not words:
            continue
        key = words[0].lower()
        if expect == "solid":
            if key != "solid":
                raise WorldError(  # nothing of the line is echoed: it need not be an STL file at all
                    "not an STL file: an ASCII STL starts with 'solid'", file=path, line=lineno
                )
            expect = "facet"
        elif key == "facet" and expect == "facet":
            if len(words) < 2 or words[1].lower() != "normal":
                raise WorldError("expected 'facet normal nx ny nz'", file=path, line=lineno)
            expect, in_facet = "outer", 0
        elif key == "endsolid" and expect == "facet":
            expect = "solid"  # several solids may follow one another
        elif key == "outer" and expect == "outer":
            expect = "vertex"
        elif key == "vertex" and expect == "vertex":
            if len(words) != 4:
                raise WorldError("expected 'vertex x y z'", file=path, line=lineno)
            try:
                xyz = (float(words[1]), float(words[2]), float(words[3]))
            except ValueError:
                raise WorldError(
                    f"vertex coordinates must be numbers, found {' '.join(words[1:])!r}",
                    file=path,
                    line=lineno,
                ) from None
            if not all(np.isfinite(xyz)):
                raise WorldError("vertex coordinates must be finite", file=path, line=lineno)
            vertices.append(xyz)
            in_facet += 1
            if in_facet == 3:
                expect = "endloop"
        elif key == "endloop" and expect == "endloop":
            expect = "endfacet"
        elif key == "endfacet" and expect == "endfacet":
            expect = "facet"
        else:
            wanted = {
                "facet": "'facet normal' or 'endsolid'",
                "outer": "'outer loop'",
                "vertex": "'vertex x y z' (3 per facet)",
                "endloop": "'endloop'",
                "endfacet": "'endfacet'",
            }[expect]
            raise WorldError(f"expected {wanted}, found {raw.strip()[:40]!r}", file=path, line=lineno)
    if expect not in ("solid", "facet"):
        raise WorldError("ASCII STL ends inside a facet", file=path, line=text.count("\n") + 1)
    if expect == "solid" and not vertices and not text.strip():
        raise WorldError("STL file is empty", file=path)
    return np.asarray(vertices, dtype=np.float64).reshape(-1, 3, 3)


def facet_normals(triangles: np.ndarray) -> np.ndarray:
    """Unit normals ``(n, 3)`` from the winding order (counter-clockwise seen from outside); degenerate
    triangles get a zero normal."""
    cross = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    norm = np.linalg.norm(cross, axis=1)
    out = np.zeros_like(cross)
    ok = norm > 1e-15
    out[ok] = cross[ok] / norm[ok, None]
    return out


def write_binary_stl(path: str | Path, triangles: np.ndarray) -> None:
    """Write triangles as a binary STL (used by tests and to convert ASCII scenes)."""
    tris = np.asarray(triangles, dtype=np.float64).reshape(-1, 3, 3)
    record = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    out = np.zeros(len(tris), dtype=record)
    out["normal"] = facet_normals(tris)
    out["v"] = tris
    Path(path).write_bytes(
        b"hillclimb binary STL".ljust(_BINARY_HEADER, b" ") + struct.pack("<I", len(tris)) + out.tobytes()
    )
