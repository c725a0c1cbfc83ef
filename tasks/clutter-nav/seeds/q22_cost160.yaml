# clutter-nav seed monolith 22 of 25 (written by scripts/make_nav_seeds.py).
# grid index 473 (0-based) of the paper's 768-configuration sweep; sorted position 703 of 767
# (cost quantile 0.917); per-step cost 160.000000.
# R0 50, max_range 10, fov 2*pi, n_samples 1024, n_iters 3, horizon 2, period 4
task: clutter-nav
name: monolith-q22
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 50, max_range 10, fov 2*pi, n_samples 1024, n_iters 3, horizon 2, period 4).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 50, max_range: 10, fov: 6.283185307179586}
    planner: {n_samples: 1024, n_iters: 3, horizon: 2, period: 4}
transitions: []
initial:
  - {mode: monolith}
