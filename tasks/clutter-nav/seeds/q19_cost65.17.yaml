# clutter-nav seed monolith 19 of 25 (written by scripts/make_nav_seeds.py).
# grid index 763 (0-based) of the paper's 768-configuration sweep; sorted position 607 of 767
# (cost quantile 0.791); per-step cost 65.175000.
# R0 50, max_range 15, fov 2*pi, n_samples 1024, n_iters 5, horizon 2, period 10
task: clutter-nav
name: monolith-q19
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 50, max_range 15, fov 2*pi, n_samples 1024, n_iters 5, horizon 2, period 10).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 50, max_range: 15, fov: 6.283185307179586}
    planner: {n_samples: 1024, n_iters: 5, horizon: 2, period: 10}
transitions: []
initial:
  - {mode: monolith}
