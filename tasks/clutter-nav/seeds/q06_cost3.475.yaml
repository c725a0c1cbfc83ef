# clutter-nav seed monolith 06 of 25 (written by scripts/make_nav_seeds.py).
# grid index 427 (0-based) of the paper's 768-configuration sweep; sorted position 192 of 767
# (cost quantile 0.250); per-step cost 3.475000.
# R0 10, max_range 15, fov 2*pi, n_samples 256, n_iters 3, horizon 2, period 10
task: clutter-nav
name: monolith-q06
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 10, max_range 15, fov 2*pi, n_samples 256, n_iters 3, horizon 2, period 10).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 10, max_range: 15, fov: 6.283185307179586}
    planner: {n_samples: 256, n_iters: 3, horizon: 2, period: 10}
transitions: []
initial:
  - {mode: monolith}
