# clutter-nav seed monolith 09 of 25 (written by scripts/make_nav_seeds.py).
# grid index 353 (0-based) of the paper's 768-configuration sweep; sorted position 288 of 767
# (cost quantile 0.375); per-step cost 5.031250.
# R0 8, max_range 15, fov pi/3, n_samples 256, n_iters 3, horizon 2, period 4
task: clutter-nav
name: monolith-q09
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 8, max_range 15, fov pi/3, n_samples 256, n_iters 3, horizon 2, period 4).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 8, max_range: 15, fov: 1.0471975511965976}
    planner: {n_samples: 256, n_iters: 3, horizon: 2, period: 4}
transitions: []
initial:
  - {mode: monolith}
