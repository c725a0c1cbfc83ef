# clutter-nav seed monolith 15 of 25 (written by scripts/make_nav_seeds.py).
# grid index 576 (0-based) of the paper's 768-configuration sweep; sorted position 479 of 767
# (cost quantile 0.625); per-step cost 21.500000.
# R0 8, max_range 10, fov pi/3, n_samples 256, n_iters 5, horizon 2, period 1
task: clutter-nav
name: monolith-q15
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 8, max_range 10, fov pi/3, n_samples 256, n_iters 5, horizon 2, period 1).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 8, max_range: 10, fov: 1.0471975511965976}
    planner: {n_samples: 256, n_iters: 5, horizon: 2, period: 1}
transitions: []
initial:
  - {mode: monolith}
