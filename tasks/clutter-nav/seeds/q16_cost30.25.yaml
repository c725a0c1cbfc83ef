# clutter-nav seed monolith 16 of 25 (written by scripts/make_nav_seeds.py).
# grid index 364 (0-based) of the paper's 768-configuration sweep; sorted position 511 of 767
# (cost quantile 0.666); per-step cost 30.250000.
# R0 8, max_range 15, fov 2*pi, n_samples 256, n_iters 3, horizon 5, period 1
task: clutter-nav
name: monolith-q16
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 8, max_range 15, fov 2*pi, n_samples 256, n_iters 3, horizon 5, period 1).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 8, max_range: 15, fov: 6.283185307179586}
    planner: {n_samples: 256, n_iters: 3, horizon: 5, period: 1}
transitions: []
initial:
  - {mode: monolith}
