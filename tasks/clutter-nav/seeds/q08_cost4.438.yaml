# clutter-nav seed monolith 08 of 25 (written by scripts/make_nav_seeds.py).
# grid index 61 (0-based) of the paper's 768-configuration sweep; sorted position 256 of 767
# (cost quantile 0.334); per-step cost 4.437500.
# R0 2, max_range 15, fov 2*pi, n_samples 1024, n_iters 1, horizon 5, period 4
task: clutter-nav
name: monolith-q08
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 2, max_range 15, fov 2*pi, n_samples 1024, n_iters 1, horizon 5, period 4).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 2, max_range: 15, fov: 6.283185307179586}
    planner: {n_samples: 1024, n_iters: 1, horizon: 5, period: 4}
transitions: []
initial:
  - {mode: monolith}
