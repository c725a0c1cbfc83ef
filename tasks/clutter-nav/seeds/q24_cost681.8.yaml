# clutter-nav seed monolith 24 of 25 (written by scripts/make_nav_seeds.py).
# grid index 764 (0-based) of the paper's 768-configuration sweep; sorted position 767 of 767
# (cost quantile 1.000); per-step cost 681.750000.
# R0 50, max_range 15, fov 2*pi, n_samples 1024, n_iters 5, horizon 5, period 1
task: clutter-nav
name: monolith-q24
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 50, max_range 15, fov 2*pi, n_samples 1024, n_iters 5, horizon 5, period 1).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 50, max_range: 15, fov: 6.283185307179586}
    planner: {n_samples: 1024, n_iters: 5, horizon: 5, period: 1}
transitions: []
initial:
  - {mode: monolith}
