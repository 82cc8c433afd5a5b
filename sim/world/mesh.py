"""Static scene mesh → :class:`~sim.world.model.Solid` prisms.

CyberSim's scenes (SPEC §5) are built from vertical-sided blocks: every wall or block shows up in the
mesh as horizontal upward faces at its top height. So the footprint of everything of height ``h`` is the
union of the upward faces at ``h``; a solid is the prism from the floor to ``h`` over that footprint.
Solids may overlap (a raised rim standing on a block is a taller, smaller prism inside a lower one): the
obstacle is their union and the surface height at a point is the highest prism over it.

Footprints must be simple polygons (``Solid`` contract), so:

* holes too small for the robot to enter (the cavities of hollow bricks) are filled;
* remaining holes (the perimeter wall ring, a ring of bricks around a free area) are removed by cutting
  the polygon along the horizontal lines through each hole's lowest and highest points — a rectangular
  ring becomes four rectangles.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon, box
from shapely.geometry.polygon import orient
from shapely.ops import unary_union

from sim.world.model import Solid
from sim.world.stl import facet_normals

#: robot body radius (SPEC §3): holes that cannot hold a disc this size are filled.
ROBOT_RADIUS = 0.165
#: top faces closer than this in height are one level (the STL stores float32-ish decimals).
LEVEL_TOLERANCE = 5e-4
#: upward faces lower than this are the floor, not a solid.
FLOOR_TOLERANCE = 5e-3
#: coordinates are snapped to this grid (1 µm) so footprints are reproducible and short to write.
GRID = 1e-6
_MIN_AREA = 1e-6


def mesh_solids(triangles: np.ndarray, *, prefix: str = "") -> tuple[tuple[Solid, ...], list[str]]:
    """Convert a scene mesh (``(n, 3, 3)`` world metres) into solids and a list of warnings.

    Pieces touching the mesh's outer bounding box are named ``wall-<k>``, the others ``block-<k>``.
    """
    warnings: list[str] = []
    if len(triangles) == 0:
        return (), warnings
    normals = facet_normals(triangles)
    nz = normals[:, 2]
    zmax = triangles[:, :, 2].max(axis=1)
    zmean = triangles[:, :, 2].mean(axis=1)
    flat_up = nz > 0.999
    sloped_up = (nz > 0.01) & ~flat_up & (zmax > FLOOR_TOLERANCE)
    if sloped_up.any():
        warnings.append(
            f"the STL scene has {int(sloped_up.sum())} sloped upward facet(s); they are modelled "
            "as vertical prisms up to their highest point (not drivable; the CyberSim importer "
            "turns such meshes into terrain, sim.terrain)"
        )
    heights = np.where(flat_up, zmean, zmax)
    chosen = (flat_up | sloped_up) & (heights > FLOOR_TOLERANCE)
    levels = _cluster_levels(heights[chosen])
    xy_min = triangles[:, :, :2].reshape(-1, 2).min(axis=0)
    xy_max = triangles[:, :, :2].reshape(-1, 2).max(axis=0)
    pieces: list[tuple[float, Polygon]] = []
    for level in levels:
        sel = chosen & (np.abs(heights - level) <= LEVEL_TOLERANCE)
        tris = [Polygon(t[:, :2]) for t in triangles[sel]]
        area = unary_union([t for t in tris if t.area > 0.0])
        # close the hairline cracks between triangles of one face without rounding corners
        area = area.buffer(1e-7, join_style="mitre").buffer(-1e-7, join_style="mitre")
        area = shapely.set_precision(area, GRID)
        for poly in _polygons(area):
            for piece in _simple_pieces(_fill_small_holes(poly)):
                pieces.append((round(float(level), 6), piece))
    pieces.sort(key=lambda hp: (-hp[0], round(hp[1].centroid.x, 3), round(hp[1].centroid.y, 3)))
    solids: list[Solid] = []
    counts = {"wall": 0, "block": 0}
    for height, poly in pieces:
        x0, y0, x1, y1 = poly.bounds
        kind = (
            "wall" if min(x0 - xy_min[0], y0 - xy_min[1], xy_max[0] - x1, xy_max[1] - y1) < 1e-4 else "block"
        )
        counts[kind] += 1
        solids.append(
            Solid(name=f"{prefix}{kind}-{counts[kind]}", footprint=footprint_tuple(poly), height=height)
        )
    return tuple(solids), warnings


def footprint_tuple(poly: Polygon) -> tuple[tuple[float, float], ...]:
    """Counter-clockwise exterior ring without the closing vertex, rounded to :data:`GRID`."""
    ring = list(orient(poly, 1.0).exterior.coords)[:-1]
    return tuple((round(float(x), 6) + 0.0, round(float(y), 6) + 0.0) for x, y in ring)


def _cluster_levels(heights: np.ndarray) -> list[float]:
    levels: list[float] = []
    for h in np.sort(heights):
        if not levels or h - levels[-1] > LEVEL_TOLERANCE:
            levels.append(float(h))
    # a level is represented by the median of its members so float noise does not pick the height
    return [float(np.median(heights[np.abs(heights - lv) <= LEVEL_TOLERANCE])) for lv in levels]


def _polygons(geom: shapely.Geometry) -> list[Polygon]:
    if isinstance(geom, Polygon):
        return [geom] if geom.area > _MIN_AREA else []
    if hasattr(geom, "geoms"):
        out: list[Polygon] = []
        for g in geom.geoms:
            out.extend(_polygons(g))
        return out
    return []


def _fill_small_holes(poly: Polygon) -> Polygon:
    keep = [ring for ring in poly.interiors if not Polygon(ring).buffer(-ROBOT_RADIUS).is_empty]
    return Polygon(poly.exterior, keep)


def _simple_pieces(poly: Polygon, depth: int = 0) -> list[Polygon]:
    """Cut ``poly`` into hole-free pieces along horizontal lines through its first hole's extremes."""
    poly = poly.simplify(GRID, preserve_topology=True)
    if not poly.interiors:
        return [poly] if poly.area > _MIN_AREA else []
    x0, y0, x1, y1 = poly.bounds
    hy0, hy1 = Polygon(poly.interiors[0]).bounds[1::2]
    if depth > 20:  # cannot happen for valid polygons; keep the hole-free outline rather than loop
        return [Polygon(poly.exterior)]
    pad = 1.0
    bands = [
        box(x0 - pad, y0 - pad, x1 + pad, hy0),
        box(x0 - pad, hy0, x1 + pad, hy1),
        box(x0 - pad, hy1, x1 + pad, y1 + pad),
    ]
    if hy1 - hy0 < GRID:  # a degenerate hole: cut vertically through it instead
        hx = Polygon(poly.interiors[0]).centroid.x
        bands = [box(x0 - pad, y0 - pad, hx, y1 + pad), box(hx, y0 - pad, x1 + pad, y1 + pad)]
    out: list[Polygon] = []
    for band in bands:
        part = shapely.set_precision(poly.intersection(band), GRID)
        for piece in _polygons(part):
            out.extend(_simple_pieces(piece, depth + 1))
    return out


def union_footprint(solids: tuple[Solid, ...]) -> Polygon | MultiPolygon:
    """The union of the solids' footprints (for pictures and occupancy grids)."""
    return unary_union([Polygon(s.footprint) for s in solids])
