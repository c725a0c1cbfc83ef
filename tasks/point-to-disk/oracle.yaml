# J_oracle of point-to-disk: the full-state reference controller (observes the privileged
# state (|x|, cos θ, sin θ), one mode, no sensing cost), trained by `lemca oracle point-to-disk`
# at the cpu budget (2 seeds, best kept) and measured by `lemca evaluate` (1000 episodes,
# seed 12345). lemca evaluate divides a design's J by J_oracle_mean (J_oracle_ratio).
# For reference: J* ≈ 454 (tasks/point-to-disk/README.md), a hand-written proportional
# controller reaches 455.9 (engine/sim/README.md).
J_oracle_mean: 453.066
J_oracle_std: 4.214
budget: cpu
episodes: 1000
date: 2026-12-13
code_version: b700cd8cff76-dirty
wall_s: 396
