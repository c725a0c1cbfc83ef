# clutter-nav seed monolith 11 of 25 (written by scripts/make_nav_seeds.py).
# grid index 337 (0-based) of the paper's 768-configuration sweep; sorted position 352 of 767
# (cost quantile 0.459); per-step cost 7.125000.
# R0 8, max_range 10, fov pi/3, n_samples 1024, n_iters 3, horizon 2, period 4
task: clutter-nav
name: monolith-q11
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 8, max_range 10, fov pi/3, n_samples 1024, n_iters 3, horizon 2, period 4).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 8, max_range: 10, fov: 1.0471975511965976}
    planner: {n_samples: 1024, n_iters: 3, horizon: 2, period: 4}
transitions: []
initial:
  - {mode: monolith}
