"""Per-setting statistics of a sweep (SPEC §6): success rate with a Wilson interval, outcome counts,
Kaplan–Meier summaries of mission and search time with unfinished runs censored, restricted mean, and
a log-rank test against the thesis default setting.

Censoring rule. A run's *mission time* is an event only when the outcome is ``success``; every other
run (timeout, fell, stuck, climb failed, wrong hill, false hill, error) never completed the mission within
the cap, so it is right-censored **at the cap**. Censoring at the cap rather than at the moment the run ended
keeps censoring non-informative: a run that fell at 300 s is not "still going" at 300 s, it is a run
that will not succeed by the cap. *Search time* is an event when the hill was really found (the climb
machine was entered and the outcome is not ``false_hill``), censored at the cap otherwise.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy import stats

OUTCOMES = (
    "success", "false_hill", "climb_failed", "wrong_hill", "fell", "timeout", "stuck", "error",
    "contract_violation",
)


def wilson_interval(successes: int, n: int, *, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion (Wilson 1927; Newcombe 1998, method 3).

    :returns: ``(low, high)``; ``(0, 1)`` when ``n == 0``.
    """
    if n == 0:
        return 0.0, 1.0
    z = float(stats.norm.ppf(0.5 + confidence / 2.0))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    # exact bounds at 0 and n (rounding would otherwise put the interval a hair off the estimate)
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return low, high


def median_interval(values: Sequence[float], *, confidence: float = 0.95, resamples: int = 5000,
                    seed: int = 0) -> tuple[float, float]:
    """Percentile-bootstrap interval of the median of ``values`` (scipy.stats.bootstrap; seeded, so the
    same values always give the same interval).

    The median of a few hundred chaotic search times is a noisy figure: on 200 fresh worlds its 95 %
    interval spans ~120-170 s (README, sixth round), so one set's median against a fixed bar says little.

    :returns: ``(low, high)``; ``(nan, nan)`` for fewer than two values.
    """
    x = np.asarray(values, dtype=float)
    if x.size < 2:
        return math.nan, math.nan
    res = stats.bootstrap((x,), np.median, confidence_level=confidence, n_resamples=resamples,
                          method="percentile", random_state=np.random.default_rng(seed))
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


@dataclass(frozen=True)
class Survival:
    """Kaplan–Meier summary of one time variable.

    Quantiles are ``None`` when the KM curve never falls to that level (more than that share of runs
    never had the event before the cap): report them as "> cap".
    """

    events: int
    n: int
    median: float | None
    q1: float | None
    q3: float | None
    restricted_mean: float
    cap: float
    times: tuple[float, ...] = field(default=(), repr=False)
    survival: tuple[float, ...] = field(default=(), repr=False)


def _censored(times: Sequence[float], observed: Sequence[bool], *, cap: float) -> stats.CensoredData:
    t = np.asarray(times, dtype=float)
    e = np.asarray(observed, dtype=bool)
    return stats.CensoredData(uncensored=t[e], right=np.full(int((~e).sum()), cap))


def _km_quantile(times: np.ndarray, surv: np.ndarray, level: float) -> float | None:
    """Smallest time at which the KM survival is at or below ``level`` (standard KM quantile)."""
    below = np.nonzero(surv <= level + 1e-12)[0]
    return float(times[below[0]]) if below.size else None


def kaplan_meier(times: Sequence[float], observed: Sequence[bool], *, cap: float) -> Survival:
    """KM estimate (``scipy.stats.ecdf`` on ``CensoredData``) with unobserved runs censored at ``cap``.

    :param times: event times (only entries with ``observed`` true are used).
    :param observed: whether each run had the event.
    :param cap: the time cap; censoring time and upper limit of the restricted mean.
    """
    n = len(times)
    events = int(np.count_nonzero(observed))
    if events == 0:
        return Survival(0, n, None, None, None, restricted_mean=cap, cap=cap, times=(0.0,), survival=(1.0,))
    sf = stats.ecdf(_censored(times, observed, cap=cap)).sf
    t, s = np.asarray(sf.quantiles, dtype=float), np.asarray(sf.probabilities, dtype=float)
    # drop the censoring-only point at the cap (its survival equals the previous step)
    keep = np.ones(t.size, dtype=bool)
    keep[1:] = s[1:] != s[:-1]
    t, s = t[keep], s[keep]
    # restricted mean: area under the step curve S(t) on [0, cap]
    edges = np.concatenate(([0.0], np.minimum(t, cap), [cap]))
    levels = np.concatenate(([1.0], s))
    rmst = float(np.sum(levels * np.diff(edges)))
    return Survival(
        events,
        n,
        _km_quantile(t, s, 0.5),
        _km_quantile(t, s, 0.75),
        _km_quantile(t, s, 0.25),
        rmst,
        cap,
        tuple(t.tolist()),
        tuple(s.tolist()),
    )


def logrank_p(
    a: tuple[Sequence[float], Sequence[bool]], b: tuple[Sequence[float], Sequence[bool]], *, cap: float
) -> float | None:
    """Two-sided log-rank p-value (``scipy.stats.logrank``) of two samples ``(times, observed)``;
    ``None`` when it is undefined (an empty sample, or no event in either)."""
    if not len(a[0]) or not len(b[0]) or not (any(a[1]) or any(b[1])):
        return None
    res = stats.logrank(_censored(*a, cap=cap), _censored(*b, cap=cap))
    p = float(res.pvalue)
    return None if math.isnan(p) else p


@dataclass(frozen=True)
class RunRecord:
    """The fields of one stored run the statistics need."""

    outcome: str
    mission_time: float
    search_time: float | None


def mission_sample(runs: Sequence[RunRecord]) -> tuple[list[float], list[bool]]:
    """``(times, observed)`` for mission time: an event only for ``success``."""
    return [r.mission_time for r in runs], [r.outcome == "success" for r in runs]


def search_sample(runs: Sequence[RunRecord]) -> tuple[list[float], list[bool]]:
    """``(times, observed)`` for search time: an event when the real hill was found."""
    times = [
        r.mission_time if r.search_time is None or r.outcome == "false_hill" else r.search_time for r in runs
    ]
    return times, [r.search_time is not None and r.outcome != "false_hill" for r in runs]


@dataclass(frozen=True)
class SettingSummary:
    """Everything the report prints for one setting (on one world, or pooled over worlds)."""

    n: int
    successes: int
    success_low: float
    success_high: float
    outcomes: dict[str, int]
    mission: Survival
    search: Survival
    logrank_p: float | None = None

    @property
    def success_rate(self) -> float:
        return self.successes / self.n if self.n else 0.0


def summarise(
    runs: Sequence[RunRecord], *, cap: float, baseline: Sequence[RunRecord] | None = None
) -> SettingSummary:
    """Summarise the runs of one setting; ``baseline`` (the thesis default setting's runs on the same
    world) adds a log-rank p-value on mission time (``None`` when this is the baseline itself)."""
    counts = Counter(r.outcome for r in runs)
    ok = counts.get("success", 0)
    lo, hi = wilson_interval(ok, len(runs))
    p = None
    if baseline is not None and baseline is not runs:
        p = logrank_p(mission_sample(runs), mission_sample(baseline), cap=cap)
    return SettingSummary(
        n=len(runs),
        successes=ok,
        success_low=lo,
        success_high=hi,
        outcomes={o: counts[o] for o in OUTCOMES if counts.get(o)},
        mission=kaplan_meier(*mission_sample(runs), cap=cap),
        search=kaplan_meier(*search_sample(runs), cap=cap),
        logrank_p=p,
    )
