# clutter-nav seed monolith 03 of 25 (written by scripts/make_nav_seeds.py).
# grid index 66 (0-based) of the paper's 768-configuration sweep; sorted position 96 of 767
# (cost quantile 0.125); per-step cost 2.187500.
# R0 8, max_range 10, fov pi/3, n_samples 256, n_iters 1, horizon 2, period 8
task: clutter-nav
name: monolith-q03
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 8, max_range 10, fov pi/3, n_samples 256, n_iters 1, horizon 2, period 8).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 8, max_range: 10, fov: 1.0471975511965976}
    planner: {n_samples: 256, n_iters: 1, horizon: 2, period: 8}
transitions: []
initial:
  - {mode: monolith}
