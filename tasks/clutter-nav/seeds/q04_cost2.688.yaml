# clutter-nav seed monolith 04 of 25 (written by scripts/make_nav_seeds.py).
# grid index 78 (0-based) of the paper's 768-configuration sweep; sorted position 128 of 767
# (cost quantile 0.167); per-step cost 2.687500.
# R0 8, max_range 10, fov 2*pi, n_samples 256, n_iters 1, horizon 5, period 8
task: clutter-nav
name: monolith-q04
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 8, max_range 10, fov 2*pi, n_samples 256, n_iters 1, horizon 5, period 8).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 8, max_range: 10, fov: 6.283185307179586}
    planner: {n_samples: 256, n_iters: 1, horizon: 5, period: 8}
transitions: []
initial:
  - {mode: monolith}
