# clutter-nav seed monolith 21 of 25 (written by scripts/make_nav_seeds.py).
# grid index 766 (0-based) of the paper's 768-configuration sweep; sorted position 671 of 767
# (cost quantile 0.875); per-step cost 85.218750.
# R0 50, max_range 15, fov 2*pi, n_samples 1024, n_iters 5, horizon 5, period 8
task: clutter-nav
name: monolith-q21
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 50, max_range 15, fov 2*pi, n_samples 1024, n_iters 5, horizon 5, period 8).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 50, max_range: 15, fov: 6.283185307179586}
    planner: {n_samples: 1024, n_iters: 5, horizon: 5, period: 8}
transitions: []
initial:
  - {mode: monolith}
