# point-to-disk seed monolith from the paper's seed table: GPS(sigma_xy=0.01).
task: point-to-disk
name: gps_0.01
rationale: |
  Monolith seed: one GPS with position noise 0.01 m (history 1) in every step.
modes:
  monolith:
    sensors:
      - {type: GPS, sigma_xy: 0.01, history: 1}
transitions: []
initial:
  - {mode: monolith}
