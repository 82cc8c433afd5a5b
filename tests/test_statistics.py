"""Statistics of a sweep against textbook values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hillclimb.experiments.statistics import (
    RunRecord,
    kaplan_meier,
    logrank_p,
    median_interval,
    summarise,
    wilson_interval,
)


@pytest.mark.parametrize(
    ("k", "n", "low", "high"),
    [  # Newcombe (1998), Statistics in Medicine 17:857, Table I, method 3 (Wilson score)
        (81, 263, 0.2553, 0.3662),
        (15, 148, 0.0624, 0.1605),
        (0, 20, 0.0000, 0.1611),
        (1, 29, 0.0061, 0.1718),
    ],
)
def test_wilson_matches_newcombe(k: int, n: int, low: float, high: float) -> None:
    lo, hi = wilson_interval(k, n)
    assert lo == pytest.approx(low, abs=5e-5)
    assert hi == pytest.approx(high, abs=5e-5)


def test_wilson_empty_sample_is_uninformative() -> None:
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_median_interval_covers_the_true_median() -> None:
    # lognormal "mission times" (median 300 s, as skewed as the sweeps'): the 95 % bootstrap interval of
    # the median of 200 should hold the true median in about 95 of 100 samples
    rng = np.random.default_rng(7)
    hits = 0
    for _ in range(100):
        lo, hi = median_interval(300.0 * np.exp(rng.normal(0.0, 0.9, size=200)), resamples=2000)
        hits += lo <= 300.0 <= hi
    assert 88 <= hits <= 99


def test_median_interval_is_seeded_and_needs_two_values() -> None:
    x = [120.0, 310.0, 95.0, 600.0, 330.0, 2400.0, 280.0]
    assert median_interval(x) == median_interval(x)
    lo, hi = median_interval(x)
    assert lo <= 310.0 <= hi
    assert all(math.isnan(v) for v in median_interval([5.0]))


def test_kaplan_meier_by_hand() -> None:
    # four events, none censored: S steps 1 → 3/4 → 1/2 → 1/4 → 0 at 3, 5, 7, 11.
    km = kaplan_meier([3, 5, 7, 11], [True] * 4, cap=12.0)
    assert km.survival == pytest.approx((0.75, 0.5, 0.25, 0.0))
    assert km.median == 5.0 and km.q1 == 3.0 and km.q3 == 7.0
    # area under the steps on [0, 12]: 3·1 + 2·3/4 + 2·1/2 + 4·1/4 + 1·0 = 6.5
    assert km.restricted_mean == pytest.approx(6.5)


def test_kaplan_meier_with_censoring_at_cap() -> None:
    # 5 runs: events at 2, 4, 6; two censored at the cap 10.
    # S(2) = 4/5, S(4) = 3/5, S(6) = 2/5; median (S ≤ 0.5) = 6, q1 (S ≤ 0.75) = 4, q3 never reached.
    km = kaplan_meier([2, 4, 6, 99, 99], [True, True, True, False, False], cap=10.0)
    assert km.survival == pytest.approx((0.8, 0.6, 0.4))
    assert (km.median, km.q1, km.q3) == (6.0, 4.0, None)
    # area: 2·1 + 2·0.8 + 2·0.6 + 4·0.4 = 6.4
    assert km.restricted_mean == pytest.approx(6.4)
    assert km.events == 3 and km.n == 5


def test_kaplan_meier_no_events() -> None:
    km = kaplan_meier([5.0, 7.0], [False, False], cap=10.0)
    assert km.median is None and km.restricted_mean == 10.0 and km.cap == 10.0 and km.survival == (1.0,)


def test_logrank_by_hand() -> None:
    # A dies at 1 and 3, B at 2 and 4. Risk sets give O_A − E_A = 2 − 4/3 and V = 1/4 + 2/9 + 1/4 = 13/18,
    # so χ² = (2/3)² / (13/18) = 8/13 and p = P(χ²₁ > 8/13) = 0.43276.
    p = logrank_p(([1, 3], [True, True]), ([2, 4], [True, True]), cap=10.0)
    assert p == pytest.approx(0.432768, abs=1e-5)


def test_logrank_gliomas() -> None:
    # Bland & Altman, "The logrank test", BMJ 328:1073 (2004): astrocytoma vs glioblastoma survival,
    # χ² ≈ 7.50, p ≈ 0.006 (the values scipy's documentation reproduces: statistic −2.738, p = 0.00618).
    from scipy import stats

    x = stats.CensoredData(
        uncensored=[6, 13, 21, 30, 37, 38, 49, 50, 63, 79, 86, 98, 202, 219], right=[31, 47, 80, 82, 82, 149]
    )
    y = stats.CensoredData(
        uncensored=[
            10,
            10,
            12,
            13,
            14,
            15,
            16,
            17,
            18,
            20,
            24,
            24,
            25,
            28,
            30,
            33,
            35,
            37,
            40,
            40,
            46,
            48,
            76,
            81,
            82,
            91,
            112,
            181,
        ],
        right=[34, 40, 70],
    )
    assert stats.logrank(x, y).pvalue == pytest.approx(0.00618, abs=5e-5)


def test_summarise_counts_and_censoring() -> None:
    runs = [
        RunRecord("success", 100.0, 40.0),
        RunRecord("success", 300.0, 90.0),
        RunRecord("timeout", 1000.0, None),
        RunRecord("false_hill", 50.0, 20.0),
        RunRecord("climb_failed", 400.0, 200.0),
    ]
    s = summarise(runs, cap=1000.0)
    assert s.n == 5 and s.successes == 2
    assert s.outcomes == {"success": 2, "false_hill": 1, "climb_failed": 1, "timeout": 1}
    assert (s.success_low, s.success_high) == pytest.approx(wilson_interval(2, 5))
    # mission: events 100, 300 of 5 → S = 0.8, 0.6; median not reached
    assert s.mission.survival == pytest.approx((0.8, 0.6)) and s.mission.median is None
    # search: events at 40, 90, 200 (false hill is not a find) → S = 0.8, 0.6, 0.4; median 200
    assert s.search.median == 200.0
    assert s.logrank_p is None
