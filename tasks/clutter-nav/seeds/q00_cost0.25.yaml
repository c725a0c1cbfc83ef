# clutter-nav seed monolith 00 of 25 (written by scripts/make_nav_seeds.py).
# grid index 3 (0-based) of the paper's 768-configuration sweep; sorted position 0 of 767
# (cost quantile 0.000); per-step cost 0.250000.
# R0 2, max_range 10, fov pi/3, n_samples 256, n_iters 1, horizon 2, period 10
task: clutter-nav
name: monolith-q00
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 2, max_range 10, fov pi/3, n_samples 256, n_iters 1, horizon 2, period 10).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 2, max_range: 10, fov: 1.0471975511965976}
    planner: {n_samples: 256, n_iters: 1, horizon: 2, period: 10}
transitions: []
initial:
  - {mode: monolith}
