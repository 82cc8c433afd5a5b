"""The ninth round's probes (docs/improved.md), reproducible: each is a copy of
``statecharts/charts/improved.yaml`` with one new parameter whose default leaves the chart as it is,
swept against the chart's own behaviour and compared world by world.

* ``follow-straight``: Follow Straight's speed its own parameter (``FOLLOW_STRAIGHT``), 275 (the chart)
  against 325 / 375 / 425 mm/s, design worlds ``mixed`` 2000-2399;
* ``soft-veer``: a soft veer beside each hard one (``Follow Toward Soft`` / ``Follow Away Soft``, inner
  wheel ``FOLLOW_SOFT``, between ``FOLLOW_FAR_HARD`` and ``FOLLOW_FAR`` / ``FOLLOW_NEAR`` and
  ``FOLLOW_NEAR_HARD``; the hard bounds equal to the band: the chart), five settings, the same worlds;
* ``up-stall``: ``UP_STALL`` ticks of Drive Up without a change of ``netDistance`` and no bumper make the
  way up a dead end (down and away, as ``GIVE_UP``); 0 (the chart) against 200 on ``ramps-and-hills``
  (50 jittered seeds; needs ../shared/cybersim or $HILLCLIMB_CYBERSIM).

The chart copies, specs and result databases go to ``--out``; then, per setting: success, the median
successful mission, and against the chart's setting the worlds won / lost, and over the shared
successes the median change, the geometric mean of the time ratio and the Wilcoxon p. Deterministic (the
sweeps are). Run::

    python scripts/ninth_round_probes.py --out probes9 [--only follow-straight soft-veer up-stall]

A chart text the copies no longer fit stops with one message naming the anchor that was not found.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
from collections.abc import Callable
from pathlib import Path

from scipy import stats

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from hillclimb.errors import HillclimbError  # noqa: E402
from hillclimb.experiments.executor import run_sweep  # noqa: E402
from hillclimb.experiments.spec import ExperimentSpec, load_spec  # noqa: E402
from hillclimb.experiments.store import ResultStore  # noqa: E402

CHART = REPO / "statecharts" / "charts" / "improved.yaml"
DESIGN = "worlds: [{generate: {seeds: [2000, 2400], family: mixed}}]\nseeds: {seeds}"
TERRAIN = "worlds: [ramps-and-hills]\nseeds: 50"


class ChartChanged(Exception):
    """The chart no longer holds a text a probe edits."""


def replace_once(text: str, old: str, new: str) -> str:
    if text.count(old) != 1:
        raise ChartChanged(f"{CHART.name}: expected the text {old.strip().splitlines()[0]!r} once, found it "
                           f"{text.count(old)} times (the chart changed since the ninth round)")
    return text.replace(old, new)


def follow_straight(chart: str) -> str:
    """Follow Straight's wheels at FOLLOW_STRAIGHT (default 275 = FOLLOW_SPEED: the chart)."""
    chart = replace_once(chart, "    FOLLOW_INNER: int = 100",
                         "    FOLLOW_STRAIGHT: int = 275  # mm/s, both wheels in Follow Straight [1, 500]\n"
                         "    FOLLOW_INNER: int = 100")
    return replace_once(chart, """              - name: Follow Straight
                on entry: |
                  leftWheelSpeed = FOLLOW_SPEED
                  rightWheelSpeed = FOLLOW_SPEED""", """              - name: Follow Straight
                on entry: |
                  leftWheelSpeed = FOLLOW_STRAIGHT
                  rightWheelSpeed = FOLLOW_STRAIGHT""")


def soft_veer(chart: str) -> str:
    """follow_straight plus a soft veer toward and away from the wall (off at the defaults)."""
    chart = replace_once(follow_straight(chart), "    FOLLOW_INNER: int = 100", """\
    FOLLOW_SOFT: int = 200  # mm/s, inner wheel of a soft veer [-500, 500]
    FOLLOW_FAR_HARD: int = 250  # signal below it: hard veer toward (FOLLOW_FAR: no soft veer) [0, 4095]
    FOLLOW_NEAR_HARD: int = 600  # signal above it: hard veer away (FOLLOW_NEAR: no soft veer) [0, 4095]
    FOLLOW_INNER: int = 100""")
    i_t = chart.index("              - name: Follow Toward\n")
    i_a = chart.index("              - name: Follow Away\n")
    i_b = chart.index("              - name: Follow Backup\n")
    toward = replace_once(chart[i_t:i_a], "name: Follow Toward\n", "name: Follow Toward Soft\n")
    toward = replace_once(toward, "rightWheelSpeed = FOLLOW_INNER", "rightWheelSpeed = FOLLOW_SOFT")
    back = """                  - target: Follow Straight
                    guard: wallSignal >= FOLLOW_FAR
                    priority: 1
"""
    toward = replace_once(toward, back, back + """                  - target: Follow Toward
                    guard: wallSignal < FOLLOW_FAR_HARD
""")
    away = replace_once(chart[i_a:i_b], "name: Follow Away\n", "name: Follow Away Soft\n")
    away = replace_once(away, "leftWheelSpeed = FOLLOW_INNER", "leftWheelSpeed = FOLLOW_SOFT")
    back = """                  - target: Follow Straight
                    guard: wallSignal <= FOLLOW_NEAR
                    priority: 1
"""
    away = replace_once(away, back, back + """                  - target: Follow Away
                    guard: wallSignal > FOLLOW_NEAR_HARD
""")
    chart = chart[:i_b] + toward + away + chart[i_b:]
    return replace_once(chart, """                  - target: Follow Toward
                    guard: wallSignal < FOLLOW_FAR
                    priority: 1
                  - target: Follow Away
                    guard: wallSignal > FOLLOW_NEAR
""", """                  - target: Follow Toward
                    guard: wallSignal < FOLLOW_FAR_HARD
                    priority: 1
                  - target: Follow Toward Soft
                    guard: wallSignal >= FOLLOW_FAR_HARD and wallSignal < FOLLOW_FAR
                    priority: 1
                  - target: Follow Away
                    guard: wallSignal > FOLLOW_NEAR_HARD
                  - target: Follow Away Soft
                    guard: wallSignal > FOLLOW_NEAR and wallSignal <= FOLLOW_NEAR_HARD
""")


def up_stall(chart: str) -> str:
    """UP_STALL: a Drive Up whose odometry stands still that long (no bumper) is a dead end (0: never)."""
    chart = replace_once(chart, "    STALL_TICKS: int = 200",
                         "    UP_STALL: int = 0  # ticks of Drive Up without a netDistance change (no "
                         "bumper) that make the way up a dead end (0: never) [0, 100000]\n"
                         "    STALL_TICKS: int = 200")
    chart = replace_once(chart, "    stall: int = 0  #",
                         "    up_stall: int = 0  # ticks of Drive Up without a netDistance change\n"
                         "    d_last: int = 0  # mm, netDistance at Drive Up's last tick\n"
                         "    stall: int = 0  #")
    chart = replace_once(chart, """                  leftWheelSpeed = CLIMB_SPEED
                  rightWheelSpeed = CLIMB_SPEED
                  n = 0
                  d0 = netDistance
                  ax_f = accelX
                  ay_f = accelY
""", """                  leftWheelSpeed = CLIMB_SPEED
                  rightWheelSpeed = CLIMB_SPEED
                  n = 0
                  d0 = netDistance
                  ax_f = accelX
                  ay_f = accelY
                  up_stall = 0
                  d_last = netDistance
""")
    give_up = """                  - target: Turn Down
                    guard: GIVE_UP > 0 and (bumpLeft or bumpRight) and climb_bumps + 1 >= GIVE_UP
                    priority: 3
                    action: |
                      retreat = True
                      down_angle = wrap180(up_angle + 180.0)
                      turn_sign = turn_direction(down_angle, netAngle)
                      prefer = 0
                      esc = 0
"""
    chart = replace_once(chart, give_up, give_up + give_up.replace(
        "GIVE_UP > 0 and (bumpLeft or bumpRight) and climb_bumps + 1 >= GIVE_UP",
        "UP_STALL > 0 and not (bumpLeft or bumpRight) and netDistance == d_last "
        "and up_stall + 1 >= UP_STALL"))
    tick = """                      if abs(netDistance - d0) >= AVOID_CLEAR:
                          esc = 0
                          climb_bumps = 0
"""
    return replace_once(chart, tick, tick + """                      if netDistance == d_last:
                          up_stall = up_stall + 1
                      else:
                          up_stall = 0
                      d_last = netDistance
""")


PROBES: dict[str, tuple[Callable[[str], str], str, list[str]]] = {
    "follow-straight": (follow_straight, DESIGN, [
        "{}", "{FOLLOW_STRAIGHT: 325}", "{FOLLOW_STRAIGHT: 375}", "{FOLLOW_STRAIGHT: 425}"]),
    "soft-veer": (soft_veer, DESIGN, [
        "{}", "{FOLLOW_FAR_HARD: 150, FOLLOW_NEAR_HARD: 900}",
        "{FOLLOW_FAR_HARD: 100, FOLLOW_NEAR_HARD: 1200, FOLLOW_SOFT: 175}",
        "{FOLLOW_FAR_HARD: 150, FOLLOW_NEAR_HARD: 900, FOLLOW_STRAIGHT: 350}",
        "{FOLLOW_FAR_HARD: 100, FOLLOW_NEAR_HARD: 1200, FOLLOW_SOFT: 175, FOLLOW_STRAIGHT: 350}",
        "{FOLLOW_FAR_HARD: 150, FOLLOW_NEAR_HARD: 900, FOLLOW_STRAIGHT: 350, FOLLOW_SPEED: 350, "
        "FOLLOW_SOFT: 250}"]),
    "up-stall": (up_stall, TERRAIN, ["{}", "{UP_STALL: 200}"]),
}


def write_probe(name: str, out: Path, seeds: int) -> Path:
    """The probe's chart copy and spec in ``out`` (``seeds`` jittered starts per design world); returns
    the spec's path."""
    edit, worlds, settings = PROBES[name]
    worlds = worlds.replace("{seeds}", str(seeds))
    (out / f"{name}.yaml").write_text(edit(CHART.read_text()))
    spec = out / f"{name}-spec.yaml"
    lines = "\n".join(f"  - {s}" for s in settings)
    spec.write_text(f"""name: probe9-{name}
description: "ninth round probe {name} (scripts/ninth_round_probes.py): a copy of improved.yaml"
controller:
  kind: c
  chart: {name}.yaml
settings:
{lines}
{worlds}
faults: thesis
start_jitter:
  position_sd: 0.05
  heading_sd_deg: 10.0
max_time: 3600
batch: 10
""")
    return spec


def compare(db: Path, spec: ExperimentSpec) -> None:
    """Per setting: success and median, and paired against the chart's setting (key ''), over the
    stored runs of ``spec``'s seeds (a database may hold more: ``--seeds 10`` after ``--seeds 1``)."""
    with ResultStore(db, readonly=True) as store:
        rows = [r for r in store.runs(spec.hash) if r["seed"] in spec.seeds]
    by: dict[str, dict[tuple[str, int], tuple[str, float]]] = {}
    for r in rows:
        run = (r["outcome"], float(r["mission_time"]))
        by.setdefault(r["setting_key"], {})[(r["world"], r["seed"])] = run
    base = by[""]
    for key in sorted(by, key=len):
        runs = by[key]
        ok = [t for o, t in runs.values() if o == "success"]
        median = f"{statistics.median(ok):.0f} s" if ok else "-"
        line = f"  {key or '(the chart)':70s} {len(ok)}/{len(runs)} success, median {median}"
        if key:
            shared = [w for w in runs if w in base and runs[w][0] == base[w][0] == "success"]
            won = sum(base[w][0] != "success" and runs[w][0] == "success" for w in runs if w in base)
            lost = sum(base[w][0] == "success" and runs[w][0] != "success" for w in runs if w in base)
            line += f"; won {won}, lost {lost}"
            if shared:
                change = [runs[w][1] - base[w][1] for w in shared]
                ratio = math.exp(statistics.fmean(math.log(runs[w][1] / base[w][1]) for w in shared))
                p = stats.wilcoxon(change).pvalue if any(change) else 1.0
                line += (f"; {len(shared)} shared successes: median change "
                         f"{statistics.median(change):+.1f} s, time ratio {ratio:.3f}, Wilcoxon p = {p:.2g}")
        print(line)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True,
                    help="folder for the chart copies, specs and databases")
    ap.add_argument("--only", nargs="+", choices=sorted(PROBES), default=sorted(PROBES))
    ap.add_argument("--seeds", type=int, default=1,
                    help="jittered starts per design world (1: the figures of docs/improved.md; 10: 4 000 "
                         "runs per setting)")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    try:
        for name in args.only:
            spec = load_spec(write_probe(name, args.out, args.seeds))
            db = args.out / f"{name}.db"
            run_sweep(spec, db=db)
            print(f"{name} ({db}):")
            compare(db, spec)
    except (ChartChanged, HillclimbError) as exc:
        raise SystemExit(f"error: {exc}") from None
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
