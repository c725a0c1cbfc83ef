# clutter-nav seed monolith 01 of 25 (written by scripts/make_nav_seeds.py).
# grid index 295 (0-based) of the paper's 768-configuration sweep; sorted position 32 of 767
# (cost quantile 0.042); per-step cost 0.962500.
# R0 2, max_range 15, fov pi/3, n_samples 256, n_iters 3, horizon 5, period 10
task: clutter-nav
name: monolith-q01
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 2, max_range 15, fov pi/3, n_samples 256, n_iters 3, horizon 5, period 10).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 2, max_range: 15, fov: 1.0471975511965976}
    planner: {n_samples: 256, n_iters: 3, horizon: 5, period: 10}
transitions: []
initial:
  - {mode: monolith}
