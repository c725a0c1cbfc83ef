# clutter-nav seed monolith 18 of 25 (written by scripts/make_nav_seeds.py).
# grid index 211 (0-based) of the paper's 768-configuration sweep; sorted position 575 of 767
# (cost quantile 0.750); per-step cost 62.950000.
# R0 50, max_range 10, fov pi/3, n_samples 1024, n_iters 1, horizon 2, period 10
task: clutter-nav
name: monolith-q18
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 50, max_range 10, fov pi/3, n_samples 1024, n_iters 1, horizon 2, period 10).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 50, max_range: 10, fov: 1.0471975511965976}
    planner: {n_samples: 1024, n_iters: 1, horizon: 2, period: 10}
transitions: []
initial:
  - {mode: monolith}
