"""The README's DECOY_DOWN picture pair: design world ``mixed`` 2025 as the sweep runs it (seed 0, thesis
faults, 5 cm / 10 deg jitter, generated C), with the sixth round's chart (``DECOY_DOWN=false``) and the
seventh round's, 240 s on, zoomed on the decoy's foot. The two runs are identical until the tilt there.

Run: ``python scripts/decoy_down_pictures.py [OUT_DIR]`` (default ``docs/images``).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from sim.controllers import create_controller  # noqa: E402
from sim.mission import run_missions, start_jitter  # noqa: E402
from sim.world.generate import generate_world  # noqa: E402
from sim.world.picture import world_figure  # noqa: E402

CHART = REPO / "statecharts" / "charts" / "improved.yaml"
RUNS = (
    ("sixth", {"DECOY_DOWN": "false"}, 281.0,
     "sixth round's chart (DECOY_DOWN=false): blind back-up up the board, fell at 280.9 s"),
    ("seventh", None, 300.0, "seventh round (DECOY_DOWN): stop, turn down the fall line, drive off level"),
)


def main() -> int:
    out_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "docs" / "images"
    world = generate_world(seed=2025, family="mixed")
    pose = start_jitter(world, seed=0, position_sd=0.05, heading_sd=math.radians(10.0))
    for key, params, until, label in RUNS:
        controller = create_controller("c", n=1, chart=CHART, params=params)
        (result,) = run_missions(world, controller, seeds=[0], faults="thesis", max_time=3600.0,
                                 start_poses=[pose], record=True)
        assert result.trace is not None
        shown = (result.trace.time >= 240.0) & (result.trace.time <= until)
        fig = world_figure(world, trajectory=np.asarray(result.trace.pose[shown, :2]),
                           title=f"design 2025, 240-{int(until)} s: {label}")
        fig.axes[0].set_xlim(-0.6, 2.2)
        fig.axes[0].set_ylim(1.6, 4.4)
        path = out_dir / f"improved-2025-{key}-round.png"
        fig.savefig(path, dpi=80)
        print(f"{result.outcome} at {result.mission_time:.1f} s -> {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
