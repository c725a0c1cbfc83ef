# clutter-nav seed monolith 20 of 25 (written by scripts/make_nav_seeds.py).
# grid index 714 (0-based) of the paper's 768-configuration sweep; sorted position 639 of 767
# (cost quantile 0.833); per-step cost 79.125000.
# R0 50, max_range 10, fov 2*pi, n_samples 256, n_iters 5, horizon 2, period 8
task: clutter-nav
name: monolith-q20
rationale: |
  Monolith seed: one Radar + MPPI configuration throughout (R0 50, max_range 10, fov 2*pi, n_samples 256, n_iters 5, horizon 2, period 8).
modes:
  monolith:
    sensors:
      - {type: Radar, R0: 50, max_range: 10, fov: 6.283185307179586}
    planner: {n_samples: 256, n_iters: 5, horizon: 2, period: 8}
transitions: []
initial:
  - {mode: monolith}
