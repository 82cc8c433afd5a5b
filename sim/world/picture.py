"""Top view of a world (matplotlib, Agg, no pyplot state): floor, walls and blocks shaded by height on a
grey scale, ramps shaded along the slope on a separate colour scale (so a 0.31 m wall never looks like the
middle of a ramp) with an up-slope arrow and their top edge (a drop) marked, the start pose, and
optionally a trajectory coloured by mission phase, events (collisions, pauses) and named markers; every
mark has a legend entry."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.cm import ScalarMappable
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.colors import ListedColormap, Normalize
from matplotlib.figure import Figure
from matplotlib.legend_handler import HandlerPatch
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, FancyArrowPatch, Rectangle
from matplotlib.patches import Polygon as MplPolygon

from hillclimb.errors import WorldError
from sim.world.model import RampFace, World

ROBOT_RADIUS = 0.165  # SPEC §3
#: walls and blocks: greys from light (low) to near black (tall); cut so the lowest is still visible
OBSTACLE_CMAP = ListedColormap(colormaps["Greys"](np.linspace(0.3, 0.95, 256)), name="obstacles")
#: ramp boards: their own scale from floor level to the top edge (a different hue family from walls)
RAMP_CMAP = "YlOrBr"
CMAP = RAMP_CMAP  # kept for callers of the former single scale
FORMATS = (".png", ".svg", ".pdf")
_RAMP_STRIPS = 16
#: trajectory colour per phase (names of :data:`runtime.trace_phases.PHASES`; any other name is grey)
PHASE_COLOURS = {
    "search": "#1f77b4",
    "climb": "#e7298a",  # not the red of the drop edge
    "descent": "#9467bd",
    "paused": "#ff7f0e",
    "done": "#2ca02c",
}
#: marker style per event label; other labels get the default star
EVENT_STYLES: dict[str, dict[str, Any]] = {
    "collision": {"marker": "x", "color": "#b2182b", "ms": 6, "mew": 1.6, "ls": "none"},
    "paused": {"marker": "P", "color": "#ff7f0e", "ms": 9, "mec": "black", "mew": 0.6, "ls": "none"},
}
_SLOPE_ARROW = "#08306b"
_DROP = "#d62728"
#: a decoy ramp (issue 11 item 3): its outline and its high end (a dead end, not a drop)
_DECOY = "#7b3294"
_DEFAULT_EVENT = {"marker": "*", "color": "#ff7f0e", "ms": 12, "mec": "black", "ls": "none"}


def ramp_scale(world: World) -> ScalarMappable:
    """The colour scale of drivable ground (ramp surfaces and mesh terrain): floor level to the highest
    ramp top edge or terrain height."""
    top = max((face.top_height for face in world.ramps()), default=0.0)
    if world.terrain is not None:
        top = max(top, float(world.terrain.heights.max()))
    return ScalarMappable(norm=Normalize(vmin=0.0, vmax=max(0.05, top)), cmap=RAMP_CMAP)


def draw_world(
    ax: Axes, world: World, *, norm: Normalize | None = None, ramps: ScalarMappable | None = None
) -> ScalarMappable:
    """Draw ``world`` into ``ax`` (x/y in metres, equal aspect); returns the height colour mapping of the
    walls and blocks so the caller can add a colour bar (ramps use :func:`ramp_scale`, or ``ramps``)."""
    norm = norm or Normalize(vmin=0.0, vmax=max(0.1, _max_height(world)))
    mapping = ScalarMappable(norm=norm, cmap=OBSTACLE_CMAP)
    ramp_mapping = ramps or ramp_scale(world)
    xmin, ymin, xmax, ymax = world.arena
    ax.add_patch(
        Rectangle(
            (xmin, ymin), xmax - xmin, ymax - ymin, facecolor="#f2f0eb", edgecolor="#8a8a8a", lw=1.0, zorder=0
        )
    )
    if world.terrain is not None:
        _draw_terrain(ax, world, ramp_mapping)  # drivable ground: the ramps' scale
    if world.solids:
        polys = [np.asarray(s.footprint) for s in sorted(world.solids, key=lambda s: s.height)]
        heights = [s.height for s in sorted(world.solids, key=lambda s: s.height)]
        ax.add_collection(
            PolyCollection(
                polys,
                facecolors=mapping.to_rgba(np.asarray(heights)),
                edgecolors="#333333",
                linewidths=0.6,
                zorder=2,
            )
        )
    faces = world.ramps()
    for face in faces:
        _draw_ramp(ax, face, ramp_mapping, several=len(faces) > 1)
    for blk in world.blocks():
        corners = blk.corners()
        hull = _convex_hull(corners[:, :2])
        ax.add_patch(
            _polygon(
                hull,
                # the stub wants an ndarray; to_rgba maps a scalar to one RGBA tuple
                facecolor=mapping.to_rgba(float(corners[:, 2].max())),  # type: ignore[arg-type]
                edgecolor="black",
                lw=0.9,
                zorder=5,
            )
        )
        cx, cy = hull.mean(axis=0)
        ax.annotate(
            blk.name,
            (cx, cy),
            xytext=(0, -9),
            textcoords="offset points",
            fontsize=6.5,
            ha="center",
            va="top",
            zorder=6,
            bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none", "alpha": 0.75},
        )
    s = world.start
    ax.add_patch(
        Circle((s.x, s.y), ROBOT_RADIUS, facecolor="#ffffffcc", edgecolor="#d62728", lw=1.5, zorder=8)
    )
    ax.add_patch(
        FancyArrowPatch(
            (s.x, s.y),
            (s.x + 0.32 * math.cos(s.heading), s.y + 0.32 * math.sin(s.heading)),
            arrowstyle="-|>",
            mutation_scale=14,
            color="#d62728",
            lw=1.8,
            zorder=9,
        )
    )
    ax.annotate(
        "start",
        (s.x, s.y - ROBOT_RADIUS - 0.05),
        ha="center",
        va="top",
        fontsize=8,
        color="#d62728",
        zorder=9,
    )
    pad = 0.15
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, color="#cfcfcf", lw=0.4, zorder=1)
    ax.set_axisbelow(True)
    return mapping


def save_world_picture(
    world: World,
    path: str | Path,
    *,
    trajectory: np.ndarray | None = None,
    title: str | None = None,
    markers: dict[str, tuple[float, float]] | None = None,
    phases: np.ndarray | None = None,
    events: dict[str, np.ndarray] | None = None,
) -> None:
    """Write the top view (:func:`world_figure`) to ``path`` (.png, .svg or .pdf by extension)."""
    path = Path(path)
    if path.suffix.lower() not in FORMATS:
        raise WorldError(
            f"picture format {path.suffix!r} not supported; use one of {', '.join(FORMATS)}", field="output"
        )
    fig = world_figure(
        world, trajectory=trajectory, title=title, markers=markers, phases=phases, events=events
    )
    try:
        fig.savefig(path, dpi=130)
    except OSError as exc:
        raise WorldError(f"cannot write picture: {exc.strerror}", file=path) from None


def world_figure(
    world: World,
    *,
    trajectory: np.ndarray | None = None,
    title: str | None = None,
    markers: dict[str, tuple[float, float]] | None = None,
    phases: np.ndarray | None = None,
    events: dict[str, np.ndarray] | None = None,
) -> Figure:
    """The top view as a matplotlib figure (Agg canvas), with a legend entry for every mark.

    :param trajectory: robot centre positions, shape (N, 2), world metres; start and end are marked.
    :param markers: labelled points, ``{label: (x, y)}`` (e.g. where the hill was detected).
    :param phases: ``(N,)`` phase name per trajectory point (:data:`PHASE_COLOURS`); the trajectory is
        coloured by it, one legend entry per phase that occurs.
    :param events: ``{label: (K, 2) positions}`` drawn with :data:`EVENT_STYLES` (``collision``,
        ``paused``), legend entry with the count.
    """
    xmin, ymin, xmax, ymax = world.arena
    aspect = (ymax - ymin) / max(1e-9, xmax - xmin)
    # wide enough for the two colour bars beside a square arena, tall enough for the legend below it
    fig = Figure(figsize=(9.8, max(3.0, min(14.0, 6.6 * aspect + 1.8))), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ramps = ramp_scale(world)
    mapping = draw_world(ax, world, ramps=ramps)
    handles: list[Any] = _world_handles(world)
    if trajectory is not None:
        xy = np.asarray(trajectory, dtype=float).reshape(-1, 2)
        if len(xy):
            handles += _draw_trajectory(ax, xy, phases)
            handles.append(ax.plot(*xy[0], "o", color="#2ca02c", ms=7, mec="black", zorder=11,
                                   label="trajectory start")[0])
            handles.append(ax.plot(*xy[-1], "X", color="#d62728", ms=9, mec="black", zorder=11,
                                   label="trajectory end")[0])
    for label, points in (events or {}).items():
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(pts):
            style = EVENT_STYLES.get(label, _DEFAULT_EVENT)
            (line,) = ax.plot(pts[:, 0], pts[:, 1], zorder=12, label=f"{label} ({len(pts)})", **style)
            handles.append(line)
    for label, (mx, my) in (markers or {}).items():
        ax.plot(mx, my, "*", color="#ff7f0e", ms=12, mec="black", zorder=12)
        ax.annotate(label, (mx, my), xytext=(5, 5), textcoords="offset points", fontsize=8, zorder=12)
    fig.legend(
        handles=handles,
        handler_map={FancyArrowPatch: HandlerPatch(patch_func=_arrow_legend)},
        loc="outside lower center",  # constrained layout keeps room for it below the axes
        ncol=4,
        fontsize=7.5,
        frameon=False,
    )
    fig.colorbar(mapping, ax=ax, shrink=0.7, pad=0.01, label="wall / block height (m)")
    if world.ramps() or world.terrain is not None:
        label = "ramp surface height (m)" if world.terrain is None else "ramp / terrain height (m)"
        fig.colorbar(ramps, ax=ax, shrink=0.7, pad=0.01, label=label)
    # a figure title: constrained layout keeps room for it (an axes title over an equal-aspect axes
    # beside two colour bars was clipped at the top edge)
    fig.suptitle(title if title is not None else world.name)
    return fig


def _world_handles(world: World) -> list[Any]:
    """Legend entries for the marks every world picture has: start pose, and per ramp its slope arrow
    and its top edge (a drop)."""
    handles: list[Any] = [
        Line2D([], [], marker="o", ls="none", mfc="white", mec="#d62728", mew=1.5, ms=9,
               label="start pose (arrow: heading)")
    ]
    if world.ramps():
        handles.append(FancyArrowPatch((0, 0), (1, 0), color=_SLOPE_ARROW, label="ramp: up-slope direction"))
        handles.append(Line2D([], [], color=_DROP, lw=3.0, label="ramp top edge (a drop)"))
    if any(not f.hill for f in world.ramps()):
        handles.append(Line2D([], [], color=_DECOY, lw=2.0, ls="--",
                              label="decoy ramp (high end a dead end, not the hill)"))
    return handles


def _arrow_legend(legend: Any, orig_handle: Any, xdescent: float, ydescent: float, width: float,
                  height: float, fontsize: float) -> FancyArrowPatch:
    return FancyArrowPatch((-xdescent, height / 2 - ydescent), (width - xdescent, height / 2 - ydescent),
                           arrowstyle="-|>", mutation_scale=12, color=_SLOPE_ARROW, lw=1.8)


def _draw_trajectory(ax: Axes, xy: np.ndarray, phases: np.ndarray | None) -> list[Any]:
    """The path as one polyline per run of equal phase (a run of 7 200 s is ~480 000 points but only a
    few runs, so this stays cheap); returns one legend entry per phase drawn."""
    if phases is None:
        return ax.plot(xy[:, 0], xy[:, 1], color=PHASE_COLOURS["search"], lw=1.1, alpha=0.9, zorder=10,
                       label="trajectory")
    names = np.asarray(phases).astype(str)
    if len(names) != len(xy):
        raise WorldError(f"{len(names)} phases for {len(xy)} trajectory points", field="phases")
    cuts = np.flatnonzero(names[1:] != names[:-1]) + 1
    starts, ends = np.concatenate(([0], cuts)), np.concatenate((cuts, [len(xy)]))
    runs: dict[str, list[np.ndarray]] = {}
    for a, b in zip(starts, ends, strict=True):
        # each run ends at the next run's first point so the path has no gaps
        runs.setdefault(str(names[a]), []).append(xy[a : min(b + 1, len(xy))])
    order = [*PHASE_COLOURS, *sorted(set(runs) - set(PHASE_COLOURS))]
    handles = []
    for name in order:
        if name not in runs:
            continue
        colour = PHASE_COLOURS.get(name, "#7f7f7f")
        ax.add_collection(LineCollection(runs[name], colors=colour, linewidths=1.2, alpha=0.9, zorder=10))
        handles.append(Line2D([], [], color=colour, lw=2.0, label=f"trajectory: {name}"))
    return handles


def _draw_ramp(ax: Axes, face: RampFace, mapping: ScalarMappable, *, several: bool = False) -> None:
    """The part of the board above the floor, in strips shaded by height; arrow up-slope; top edge (the
    hill's a red drop, a decoy's a dashed purple dead end). With ``several`` ramps each label says which
    is the hill and which a decoy."""
    u0, w = face.floor_u(), face.width
    us = np.linspace(min(u0, face.floor_u(0.0), face.floor_u(w)), face.length, _RAMP_STRIPS + 1)
    strips, colours = [], []
    for a, b in zip(us[:-1], us[1:], strict=True):
        quad = np.array([face.point(a, 0), face.point(a, w), face.point(b, w), face.point(b, 0)])
        strips.append(quad[:, :2])
        # the stub wants an ndarray; to_rgba maps a scalar to one RGBA tuple
        colours.append(mapping.to_rgba(max(0.0, float(quad[:, 2].mean()))))  # type: ignore[arg-type]
    ax.add_collection(PolyCollection(strips, facecolors=colours, edgecolors="none", zorder=3))
    outline = np.array(
        [face.point(us[0], 0), face.point(us[0], w), face.point(face.length, w), face.point(face.length, 0)]
    )[:, :2]
    if face.hill:
        ax.add_patch(_polygon(outline, facecolor="none", edgecolor="#333333", lw=0.8, zorder=4))
    else:
        ax.add_patch(_polygon(outline, facecolor="none", edgecolor=_DECOY, lw=1.8, ls="--", zorder=4))
    foot = face.point(u0, w / 2)
    top = face.point(face.length, w / 2)
    tail = foot + 0.15 * (top - foot)
    ax.add_patch(
        FancyArrowPatch(
            tuple(tail[:2]),
            tuple((foot + 0.85 * (top - foot))[:2]),
            arrowstyle="-|>",
            mutation_scale=18,
            color=_SLOPE_ARROW,
            lw=2.2,
            zorder=6,
        )
    )
    edge = np.array([face.point(face.length, 0), face.point(face.length, w)])
    ax.plot(edge[:, 0], edge[:, 1], color=_DROP if face.hill else _DECOY, lw=3.0, zorder=6,
            solid_capstyle="butt")
    box_style = {"boxstyle": "round,pad=0.2", "facecolor": "white", "edgecolor": "none", "alpha": 0.8}
    out = np.asarray(face.e_u[:2]) / max(1e-12, float(np.linalg.norm(face.e_u[:2])))
    ax.annotate(
        f"{'drop' if face.hill else 'dead end'}, {face.top_height:.2f} m",
        tuple(top[:2]),
        xytext=tuple(12 * out),
        textcoords="offset points",
        ha="center",
        va="center",
        fontsize=7,
        color=_DROP if face.hill else _DECOY,
        zorder=7,
        bbox=box_style,
    )
    role = (" (hill)" if face.hill else " (decoy)") if several else ""
    ax.annotate(
        f"{face.name}{role}, {math.degrees(face.tilt):.2f}°",
        tuple(foot[:2]),
        xytext=(0, -4),
        textcoords="offset points",
        ha="center",
        va="top",
        fontsize=7,
        zorder=7,
        bbox=box_style,
    )


def _draw_terrain(ax: Axes, world: World, mapping: ScalarMappable) -> None:
    """Mesh terrain: heights shaded, hill-shaded so slopes read, cells too steep to climb hatched dark."""
    terrain = world.terrain
    assert terrain is not None
    x0, y0, x1, y1 = terrain.extent
    rgba = mapping.to_rgba(terrain.heights)
    gy, gx = np.gradient(terrain.heights, terrain.cell)
    shade = 1.0 / np.sqrt(1.0 + gx * gx + gy * gy)  # cosine of the slope: flat ground unshaded
    rgba[..., :3] *= (0.55 + 0.45 * shade)[..., None]
    half = terrain.cell / 2
    ax.imshow(rgba, origin="lower", extent=(x0 - half, x1 + half, y0 - half, y1 + half),
              interpolation="nearest", zorder=0.5)
    steep = terrain.slopes_deg() > terrain.max_slope_deg
    if steep.any():
        ax.contourf(np.linspace(x0 + half, x1 - half, steep.shape[1]),
                    np.linspace(y0 + half, y1 - half, steep.shape[0]), steep.astype(float), levels=[0.5, 1.5],
                    colors="none", hatches=["////"], zorder=0.6)
        ax.plot([], [], color="#333333", lw=0, marker="s", mfc="none",
                label=f"steeper than {terrain.max_slope_deg:g}° (wall / drop)")


def _max_height(world: World) -> float:
    # walls and blocks only: ramps and terrain have their own scale (ramp_scale)
    hs = [s.height for s in world.solids] + [float(b.corners()[:, 2].max()) for b in world.blocks()]
    return max(hs, default=0.0)


def _convex_hull(points: np.ndarray) -> np.ndarray:
    """Monotone-chain hull of 2-D points, counter-clockwise."""
    pts = sorted(set(map(tuple, np.round(points, 9))))
    if len(pts) < 3:
        return np.asarray(pts)

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while (
                len(out) >= 2
                and (
                    (out[-1][0] - out[-2][0]) * (p[1] - out[-2][1])
                    - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])
                )
                <= 0
            ):
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return np.asarray(lower[:-1] + upper[:-1])


def _polygon(points: np.ndarray, **kw: Any) -> MplPolygon:
    return MplPolygon(points, closed=True, **kw)
