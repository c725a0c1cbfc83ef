# clutter-nav seed monolith 07 of 25 (written by scripts/make_nav_seeds.py).
# grid index 435 (0-based) of the paper's 768-configuration sweep; sorted position 224 of 767
# (cost quantile 0.292); per-step cost 3.812500.
# R0 10, max_range 15, fov pi/3, n_samples 1024, n_iters 3, horizon 2, period 10
task: clutter-nav
name: monolith-q07
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 10, max_range 15, fov pi/3, n_samples 1024, n_iters 3, horizon 2, period 10).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 10, max_range: 15, fov: 1.0471975511965976}
    planner: {n_samples: 1024, n_iters: 3, horizon: 2, period: 10}
transitions: []
initial:
  - {mode: monolith}
