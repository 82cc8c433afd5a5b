# Ninth round's evaluation: fresh held-out 47001-47200, declared with its twin set (45001-45200 /
# 47001-47200) before either ran; both are reported. Family mixed, never used or looked at in design or
# tuning; thesis faults, 5 cm / 10 deg start jitter, 3 600 s cap. The candidate is BLIND_FOLLOW (a bump the
# wall sensor never sees in Bump Turn's turn is followed, veering toward it: mostly a ramp board's low
# side, docs/improved.md ninth round), chosen on the 1 600 design worlds with ten starts each
# (improved-ablation-round9: 15 554 vs 15 553 successes of 16 000, won 219 / lost 218; time ratio over
# shared successes 0.952, Wilcoxon p = 2e-18; median 328 -> 307 s). Decision rule, declared here:
# BLIND_FOLLOW stays the chart's default if and only if, paired over the pooled 400 worlds,
# holdout*-improved fails no more of the worlds holdout*-eighth-round solves than the reverse, and its
# pooled median successful mission is lower; otherwise the default reverts to false (an option). Both
# improved specs pin the value they run with.
name: holdout47-improved
description: "Issue 11 ninth round held-out evaluation: improved controller (BLIND_FOLLOW), mixed worlds 47001-47200"
controller:
  kind: c
  chart: ../../../statecharts/charts/improved.yaml
settings:
  - {BLIND_FOLLOW: true}
worlds: [{generate: {seeds: [47001, 47201], family: mixed}}]
seeds: 1
faults: thesis
start_jitter:
  position_sd: 0.05     # m
  heading_sd_deg: 10.0
max_time: 3600          # s
batch: 10
