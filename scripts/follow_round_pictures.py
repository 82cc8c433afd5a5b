"""The README's eighth-round picture: what the wall follower's shape buys, read from stored sweeps.

Left: every setting of ``improved-follow-round8`` on the 1 600 design worlds, success (Wilson 95 %)
against the median successful mission (percentile bootstrap 95 %), beside the issue's bars (95 %,
300 s). Right: the tune's best follower against the defaults block by block — the tune's training and
validation worlds, the 600 design worlds it never touched, and the two fresh sets declared before they
ran (``holdout37-*`` / ``holdout39-*``): the median moves by more between blocks than between settings.
Also the pair of design world 2134 (``improved-ablation-round8``, seed 0) under Figure 3.5's ray score and
with ``RAY_MIN_FREE=3``, each mission re-run with a trace as the sweep runs it.

Run (the sweeps first; each is deterministic, so the picture is too)::

    hillclimb sweep improved-follow-round8 -o abl8.db
    for s in 37 39; do for k in improved follow-tune; do hillclimb sweep holdout$s-$k -o h$s.db; done; done
    python scripts/follow_round_pictures.py abl8.db h37.db h39.db [-o docs/images]
"""

from __future__ import annotations

import argparse
import statistics
import sys
from collections.abc import Iterable
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from hillclimb.experiments.spec import load_spec  # noqa: E402
from hillclimb.experiments.statistics import median_interval, wilson_interval  # noqa: E402
from hillclimb.experiments.store import ResultStore  # noqa: E402
from hillclimb.experiments.tasks import MissionTask, load_task_world, run_missions_of  # noqa: E402
from sim.world.picture import world_figure  # noqa: E402

SPEC = "improved-follow-round8"
TUNED = "FOLLOW_BUMP_TURN=48,FOLLOW_FAR=185,FOLLOW_INNER=102,FOLLOW_NEAR=620,FOLLOW_SPEED=283"
#: the right panel's blocks of design worlds: label, first seed, end seed (half-open)
DESIGN_BLOCKS = (("tune training\n3000-3399", 3000, 3400), ("tune validation\n3400-3999", 3400, 4000),
                 ("design, untouched\n2000-2599", 2000, 2600))


Row = tuple[str, str, int, str, float]


def _rows(db: Path, spec_name: str | None = None) -> list[Row]:
    """``(spec name, setting key, world seed, outcome, mission time)`` of the stored runs (of one spec);
    the seed from the world references of the runs' own spec."""
    with ResultStore(db, readonly=True) as store:
        runs = [r for r in store.runs() if spec_name is None or r["spec_name"] == spec_name]
    seeds = {name: {w.label: int(w.seed or 0) for w in load_spec(name).worlds}  # generated worlds only
             for name in {r["spec_name"] for r in runs}}
    return [(r["spec_name"], r["setting_key"], seeds[r["spec_name"]][r["world"]], r["outcome"],
             float(r["mission_time"])) for r in runs]


Summary = tuple[float, tuple[float, float], float, tuple[float, float]]


def _summary(rows: Iterable[tuple[str, float]]) -> Summary:
    """Success share and its Wilson interval, median success time and its bootstrap interval."""
    rows = list(rows)
    times = [m for o, m in rows if o == "success"]
    share = len(times) / len(rows)
    return share, wilson_interval(len(times), len(rows)), statistics.median(times), median_interval(times)


def ray_score_pair(out_dir: Path) -> None:
    """Design world 2134: an hour without the hill under Figure 3.5's score, found with RAY_MIN_FREE 3."""
    spec = load_spec("improved-ablation-round8")
    for key, name in (("", "Figure 3.5's ray score (RAY_MIN_FREE 0)"), ("RAY_MIN_FREE=3", "RAY_MIN_FREE 3")):
        task = MissionTask.find(spec, 2134, key)
        world = load_task_world(task.world)
        (result,) = run_missions_of(task, record=True)
        assert result.trace is not None
        found = "" if result.search_time is None else f", hill found at {result.search_time:.0f} s"
        title = f"design 2134, {name}: {result.outcome} at {result.mission_time:.0f} s{found}"
        fig = world_figure(world, trajectory=result.trace.pose[:, :2], title=title)
        path = out_dir / f"improved-2134-{'ray-min-free' if key else 'figure-3-5'}.png"
        fig.savefig(path, dpi=70)
        plt.close(fig)
        print(f"{result.outcome} -> {path}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ablation", type=Path, help=f"results of `hillclimb sweep {SPEC}`")
    ap.add_argument("holdouts", type=Path, nargs="*",
                    help="results of holdout37-* / holdout39-* (improved, follow-tune)")
    ap.add_argument("-o", "--out-dir", type=Path, default=REPO / "docs" / "images")
    args = ap.parse_args()
    args.out_dir.mkdir(parents=True, exist_ok=True)
    spec = load_spec(SPEC)
    rows = _rows(args.ablation, SPEC)
    if not rows:
        print(f"error: {args.ablation}: no runs of {SPEC}", file=sys.stderr)
        return 2
    fig, (left, right) = plt.subplots(1, 2, figsize=(13.5, 5.6), gridspec_kw={"width_ratios": [1.25, 1]})

    for setting in spec.settings:
        share, (lo, hi), med, (mlo, mhi) = _summary((o, m) for _, k, _, o, m in rows if k == setting.key)
        label = setting.key.replace(",", ", ") or "defaults"
        colour = "black" if not setting.key else ("tab:red" if setting.key == TUNED else "tab:blue")
        left.errorbar(med, 100 * share, xerr=[[med - mlo], [mhi - med]],
                      yerr=[[100 * (share - lo)], [100 * (hi - share)]], fmt="o", color=colour,
                      ecolor=colour, alpha=0.8, capsize=2, ms=5)
        left.annotate("tuned follower" if setting.key == TUNED else label, (med, 100 * share), fontsize=7,
                      xytext=(4, 3), textcoords="offset points", color=colour)
    left.axhline(95.0, color="grey", ls="--", lw=0.8)
    left.axvline(300.0, color="grey", ls="--", lw=0.8)
    left.text(301, 95.1, "issue bars: 95 %, 300 s", fontsize=7, color="grey")
    left.set_xlabel("median successful mission (s), bootstrap 95 %")
    left.set_ylabel("success (%), Wilson 95 %")
    left.set_title(f"{SPEC}: 1 600 design worlds, one change at a time", fontsize=10)

    blocks: list[tuple[str, list[tuple[str, str, float]]]] = []
    for label, lo_seed, hi_seed in DESIGN_BLOCKS:
        blocks.append((label, [(k, o, m) for _, k, seed, o, m in rows if lo_seed <= seed < hi_seed]))
    for db in args.holdouts:
        held = _rows(db)
        names = sorted({s.split("-", 1)[0] for s, *_ in held})
        for name in names:
            seeds = sorted({seed for s, _, seed, *_ in held if s.startswith(name)})
            # the pinned defaults run as holdout*-improved, the tuned follower as holdout*-follow-tune
            mapped = [("" if s.endswith("-improved") else TUNED, o, m) for s, _, _, o, m in held
                      if s.startswith(name) and (s.endswith("-improved") or s.endswith("-follow-tune"))]
            blocks.append((f"fresh\n{seeds[0]}-{seeds[-1]}", mapped))
    for i, (_label, block) in enumerate(blocks):
        for key, dx, colour, name in (("", -0.12, "black", "defaults"),
                                      (TUNED, 0.12, "tab:red", "tuned follower")):
            share, _, med, (mlo, mhi) = _summary((o, m) for k, o, m in block if k == key)
            right.errorbar(i + dx, med, yerr=[[med - mlo], [mhi - med]], fmt="o", color=colour, capsize=3,
                           label=name if i == 0 else None)
            right.annotate(f"{100 * share:.1f} %", (i + dx, mhi), fontsize=7, ha="center", xytext=(0, 3),
                           textcoords="offset points", color=colour)
    right.axhline(300.0, color="grey", ls="--", lw=0.8)
    right.set_xticks(range(len(blocks)), [label for label, _ in blocks], fontsize=7)
    right.set_ylabel("median successful mission (s), bootstrap 95 %  (labels: success)")
    right.set_title("tuned follower vs defaults, block by block", fontsize=10)
    right.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    path = args.out_dir / "improved-eighth-round.png"
    fig.savefig(path, dpi=80)
    print(f"-> {path}")
    ray_score_pair(args.out_dir)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
