"""The README's ninth-round picture pair: design world 2039 as the sweep ``improved-ablation-round9`` runs
it (seed 0, thesis faults, 5 cm / 10 deg jitter, generated C), from 60 s to the climb, with BLIND_FOLLOW
off (the committed chart) and on. Deterministic, as the sweep is.

Run: ``python scripts/blind_follow_pictures.py [OUT_DIR]`` (default ``docs/images``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from hillclimb.experiments.spec import load_spec  # noqa: E402
from hillclimb.experiments.tasks import MissionTask, load_task_world, run_missions_of  # noqa: E402
from sim.world.picture import world_figure  # noqa: E402

SPEC, WORLD = "improved-ablation-round9", 2039
RUNS = (("off", "BLIND_FOLLOW=false"), ("on", "BLIND_FOLLOW=true"))


def main() -> int:
    out_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "docs" / "images"
    spec = load_spec(SPEC)
    for name, setting in RUNS:
        task = MissionTask.find(spec, WORLD, setting)
        world = load_task_world(task.world)
        (result,) = run_missions_of(task, record=True)
        assert result.trace is not None and result.search_time is not None
        shown = (result.trace.time >= 60.0) & (result.trace.time <= result.search_time + 5.0)
        fig = world_figure(world, trajectory=np.asarray(result.trace.pose[shown, :2]),
                           title=f"design 2039, {setting}: 60 s to the climb at {result.search_time:.0f} s")
        path = out_dir / f"improved-2039-blind-follow-{name}.png"
        fig.savefig(path, dpi=70)
        print(f"{result.outcome} at {result.mission_time:.1f} s, climb at {result.search_time:.1f} s: {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
