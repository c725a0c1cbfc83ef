# clutter-nav seed monolith 05 of 25 (written by scripts/make_nav_seeds.py).
# grid index 53 (0-based) of the paper's 768-configuration sweep; sorted position 160 of 767
# (cost quantile 0.209); per-step cost 3.031250.
# R0 2, max_range 15, fov pi/3, n_samples 1024, n_iters 1, horizon 5, period 4
task: clutter-nav
name: monolith-q05
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 2, max_range 15, fov pi/3, n_samples 1024, n_iters 1, horizon 5, period 4).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 2, max_range: 15, fov: 1.0471975511965976}
    planner: {n_samples: 1024, n_iters: 1, horizon: 5, period: 4}
transitions: []
initial:
  - {mode: monolith}
