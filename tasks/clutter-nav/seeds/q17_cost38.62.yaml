# clutter-nav seed monolith 17 of 25 (written by scripts/make_nav_seeds.py).
# grid index 676 (0-based) of the paper's 768-configuration sweep; sorted position 543 of 767
# (cost quantile 0.708); per-step cost 38.625000.
# R0 10, max_range 15, fov pi/3, n_samples 256, n_iters 5, horizon 5, period 1
task: clutter-nav
name: monolith-q17
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 10, max_range 15, fov pi/3, n_samples 256, n_iters 5, horizon 5, period 1).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 10, max_range: 15, fov: 1.0471975511965976}
    planner: {n_samples: 256, n_iters: 5, horizon: 5, period: 1}
transitions: []
initial:
  - {mode: monolith}
