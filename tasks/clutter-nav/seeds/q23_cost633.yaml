# clutter-nav seed monolith 23 of 25 (written by scripts/make_nav_seeds.py).
# grid index 452 (0-based) of the paper's 768-configuration sweep; sorted position 735 of 767
# (cost quantile 0.958); per-step cost 633.000000.
# R0 50, max_range 10, fov pi/3, n_samples 256, n_iters 3, horizon 5, period 1
task: clutter-nav
name: monolith-q23
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 50, max_range 10, fov pi/3, n_samples 256, n_iters 3, horizon 5, period 1).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 50, max_range: 10, fov: 1.0471975511965976}
    planner: {n_samples: 256, n_iters: 3, horizon: 5, period: 1}
transitions: []
initial:
  - {mode: monolith}
