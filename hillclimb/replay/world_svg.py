"""The world from above as inline SVG in world metres (the page draws the trajectory and robot into it).

Walls and blocks are shaded on a grey scale by height, ramps on a separate yellow-to-brown scale by
height along the slope (a 0.31 m wall must not look like mid-ramp, issue 13), the ramp's top edge (a
drop) is red, an arrow points up the slope. The drawing group flips y so that SVG coordinates are world
coordinates (x right, y up, headings CCW from +x).
"""

from __future__ import annotations

import html
import math
from collections.abc import Iterable

import numpy as np
from matplotlib import colormaps
from matplotlib.colors import Normalize, to_hex

from sim.world.model import World

_RAMP_STRIPS = 12
_PAD = 0.15


def _points(xy: Iterable[Iterable[float]]) -> str:
    return " ".join(f"{float(x):.4f},{float(y):.4f}" for x, y in xy)


def _hull(points: np.ndarray) -> np.ndarray:
    from shapely.geometry import MultiPoint

    hull = MultiPoint([tuple(p) for p in points]).convex_hull
    return np.asarray(hull.exterior.coords) if hasattr(hull, "exterior") else points


def world_bounds(world: World | None, xy: np.ndarray) -> tuple[float, float, float, float]:
    """Drawing extent: the arena, or (no world) the trajectory's bounding box, padded."""
    if world is not None:
        xmin, ymin, xmax, ymax = world.arena
    elif len(xy):
        xmin, ymin = (float(v) - 0.5 for v in xy.min(axis=0))
        xmax, ymax = (float(v) + 0.5 for v in xy.max(axis=0))
    else:
        xmin, ymin, xmax, ymax = -1.0, -1.0, 1.0, 1.0
    return xmin - _PAD, ymin - _PAD, xmax + _PAD, ymax + _PAD


def world_layers(world: World | None) -> tuple[str, dict[str, float]]:
    """SVG elements of the static world (inside the y-flipped group) and the height scale maxima."""
    if world is None:
        return "", {"solid": 0.0, "ramp": 0.0}
    parts: list[str] = []
    xmin, ymin, xmax, ymax = world.arena
    parts.append(f'<rect class="floor" x="{xmin}" y="{ymin}" width="{xmax - xmin}" height="{ymax - ymin}"/>')
    grid = []
    for gx in np.arange(math.ceil(xmin), math.floor(xmax) + 1):
        grid.append(f"M{gx} {ymin} L{gx} {ymax}")
    for gy in np.arange(math.ceil(ymin), math.floor(ymax) + 1):
        grid.append(f"M{xmin} {gy} L{xmax} {gy}")
    parts.append(f'<path class="grid" d="{" ".join(grid)}"/>')
    solid_top = max([s.height for s in world.solids]
                    + [float(b.corners()[:, 2].max()) for b in world.blocks()] + [0.1])
    greys = colormaps["Greys"]
    solid_norm = Normalize(vmin=-0.15 * solid_top, vmax=1.15 * solid_top)
    for solid in sorted(world.solids, key=lambda s: s.height):
        colour = to_hex(greys(solid_norm(solid.height)))
        parts.append(f'<polygon class="solid" fill="{colour}" points="{_points(solid.footprint)}">'
                     f"<title>{html.escape(solid.name)}: {solid.height:.2f} m high</title></polygon>")
    ramp_top = max([f.top_height for f in world.ramps()] + [0.1])
    browns = colormaps["YlOrBr"]
    ramp_norm = Normalize(vmin=-0.1 * ramp_top, vmax=1.25 * ramp_top)
    for face in world.ramps():
        u0, w = face.floor_u(), face.width
        us = np.linspace(min(u0, face.floor_u(0.0), face.floor_u(w)), face.length, _RAMP_STRIPS + 1)
        for a, b in zip(us[:-1], us[1:], strict=True):
            quad = np.array([face.point(a, 0), face.point(a, w), face.point(b, w), face.point(b, 0)])
            colour = to_hex(browns(ramp_norm(max(0.0, float(quad[:, 2].mean())))))
            parts.append(f'<polygon class="ramp" fill="{colour}" stroke="{colour}" '
                         f'points="{_points(quad[:, :2])}"/>')
        outline = np.array([face.point(us[0], 0), face.point(us[0], w), face.point(face.length, w),
                            face.point(face.length, 0)])[:, :2]
        tilt = math.degrees(face.tilt)
        # a decoy (issue 11 item 3) is drawn dashed, its high end a dead end rather than a drop
        kind, end = ("", "a drop") if face.hill else (" decoy", "a dead end, not the hill")
        parts.append(f'<polygon class="ramp-outline{kind}" points="{_points(outline)}"><title>'
                     f"{html.escape(face.name)}: ramp {tilt:.1f}°, top edge {face.top_height:.2f} m ({end})"
                     "</title></polygon>")
        foot, top = face.point(u0, w / 2), face.point(face.length, w / 2)
        tail, head = foot + 0.2 * (top - foot), foot + 0.8 * (top - foot)
        parts.append(f'<line class="slope" x1="{tail[0]:.4f}" y1="{tail[1]:.4f}" x2="{head[0]:.4f}" '
                     f'y2="{head[1]:.4f}" marker-end="url(#hc-arrow)"/>')
        edge = np.array([face.point(face.length, 0), face.point(face.length, w)])
        parts.append(f'<line class="{"drop" if face.hill else "dead-end"}" x1="{edge[0, 0]:.4f}" '
                     f'y1="{edge[0, 1]:.4f}" '
                     f'x2="{edge[1, 0]:.4f}" y2="{edge[1, 1]:.4f}"/>')
    for blk in world.blocks():
        corners = blk.corners()
        top_z = float(corners[:, 2].max())
        colour = to_hex(greys(solid_norm(top_z)))
        parts.append(f'<polygon class="block" fill="{colour}" points="{_points(_hull(corners[:, :2]))}">'
                     f"<title>{html.escape(blk.name)}: block, top {top_z:.2f} m</title></polygon>")
    s = world.start
    parts.append(f'<circle class="start" cx="{s.x:.4f}" cy="{s.y:.4f}" r="0.165"/>')
    tip = (s.x + 0.25 * math.cos(s.heading), s.y + 0.25 * math.sin(s.heading))
    parts.append(f'<line class="start" x1="{s.x:.4f}" y1="{s.y:.4f}" x2="{tip[0]:.4f}" y2="{tip[1]:.4f}"/>')
    return "\n".join(parts), {"solid": solid_top, "ramp": ramp_top}


def scale_stops(kind: str, top: float, n: int = 6) -> list[tuple[float, str]]:
    """Colour stops (height in m, hex) of the legend bar for ``solid`` or ``ramp`` shading."""
    if kind == "solid":
        cmap, norm = colormaps["Greys"], Normalize(vmin=-0.15 * top, vmax=1.15 * top)
    else:
        cmap, norm = colormaps["YlOrBr"], Normalize(vmin=-0.1 * top, vmax=1.25 * top)
    return [(h, to_hex(cmap(norm(h)))) for h in np.linspace(0.0, top, n)]
