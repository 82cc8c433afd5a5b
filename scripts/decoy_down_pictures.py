"""The README's DECOY_DOWN picture pair: design world ``mixed`` 2025, seed 0, re-run with a trace exactly as
the sweep ``improved-ablation-round7`` runs it (its task: thesis faults, 5 cm / 10 deg jitter, generated C,
3 600 s), with the sixth round's chart (setting ``DECOY_DOWN=false``) and the defaults, 240 s on, zoomed on
the decoy's foot. The two runs are identical until the tilt there.

Run: ``python scripts/decoy_down_pictures.py [OUT_DIR]`` (default ``docs/images``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from hillclimb.experiments.spec import load_spec  # noqa: E402
from hillclimb.experiments.tasks import MissionTask, load_task_world, run_missions_of  # noqa: E402
from sim.world.picture import world_figure  # noqa: E402

SPEC, WORLD, SEED = "improved-ablation-round7", 2025, 0
RUNS = (  # picture, the spec's setting key, last second shown, title
    ("sixth", "DECOY_DOWN=false", 281.0,
     "sixth round's chart (DECOY_DOWN=false): blind back-up up the board, fell at 280.9 s"),
    ("seventh", "", 300.0, "seventh round (DECOY_DOWN): stop, turn down the fall line, drive off level"),
)


def main() -> int:
    out_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "docs" / "images"
    spec = load_spec(SPEC)
    for key, setting, until, label in RUNS:
        task = MissionTask.find(spec, WORLD, setting, (SEED,))
        world = load_task_world(task.world)
        (result,) = run_missions_of(task, record=True)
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
