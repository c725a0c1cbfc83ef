# clutter-nav seed monolith 13 of 25 (written by scripts/make_nav_seeds.py).
# grid index 677 (0-based) of the paper's 768-configuration sweep; sorted position 415 of 767
# (cost quantile 0.541); per-step cost 9.656250.
# R0 10, max_range 15, fov pi/3, n_samples 256, n_iters 5, horizon 5, period 4
task: clutter-nav
name: monolith-q13
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 10, max_range 15, fov pi/3, n_samples 256, n_iters 5, horizon 5, period 4).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 10, max_range: 15, fov: 1.0471975511965976}
    planner: {n_samples: 256, n_iters: 5, horizon: 5, period: 4}
transitions: []
initial:
  - {mode: monolith}
