# clutter-nav seed monolith 12 of 25 (written by scripts/make_nav_seeds.py).
# grid index 169 (0-based) of the paper's 768-configuration sweep; sorted position 384 of 767
# (cost quantile 0.501); per-step cost 8.187500.
# R0 10, max_range 15, fov 2*pi, n_samples 256, n_iters 1, horizon 2, period 4
task: clutter-nav
name: monolith-q12
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 10, max_range 15, fov 2*pi, n_samples 256, n_iters 1, horizon 2, period 4).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 10, max_range: 15, fov: 6.283185307179586}
    planner: {n_samples: 256, n_iters: 1, horizon: 2, period: 4}
transitions: []
initial:
  - {mode: monolith}
