# point-to-disk seed monolith from the paper's seed table: GPS(sigma_xy=1e-6).
task: point-to-disk
name: gps_1e-6
rationale: |
  Monolith seed: one GPS with position noise 1.0e-6 m (history 1) in every step.
modes:
  monolith:
    sensors:
      - {type: GPS, sigma_xy: 1.0e-6, history: 1}
transitions: []
initial:
  - {mode: monolith}
