# clutter-nav seed monolith 02 of 25 (written by scripts/make_nav_seeds.py).
# grid index 554 (0-based) of the paper's 768-configuration sweep; sorted position 64 of 767
# (cost quantile 0.083); per-step cost 1.593750.
# R0 2, max_range 15, fov 2*pi, n_samples 256, n_iters 5, horizon 2, period 8
task: clutter-nav
name: monolith-q02
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 2, max_range 15, fov 2*pi, n_samples 256, n_iters 5, horizon 2, period 8).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 2, max_range: 15, fov: 6.283185307179586}
    planner: {n_samples: 256, n_iters: 5, horizon: 2, period: 8}
transitions: []
initial:
  - {mode: monolith}
