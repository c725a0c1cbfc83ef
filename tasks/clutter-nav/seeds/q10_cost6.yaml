# clutter-nav seed monolith 10 of 25 (written by scripts/make_nav_seeds.py).
# grid index 325 (0-based) of the paper's 768-configuration sweep; sorted position 320 of 767
# (cost quantile 0.417); per-step cost 6.000000.
# R0 8, max_range 10, fov pi/3, n_samples 256, n_iters 3, horizon 5, period 4
task: clutter-nav
name: monolith-q10
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 8, max_range 10, fov pi/3, n_samples 256, n_iters 3, horizon 5, period 4).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 8, max_range: 10, fov: 1.0471975511965976}
    planner: {n_samples: 256, n_iters: 3, horizon: 5, period: 4}
transitions: []
initial:
  - {mode: monolith}
