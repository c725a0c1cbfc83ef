# point-to-disk seed monolith from the paper's seed table: GPS(sigma_xy=0.05, history=5).
task: point-to-disk
name: gps_0.05_h5
rationale: |
  Monolith seed: one GPS with position noise 0.05 m (history 5) in every step.
modes:
  monolith:
    sensors:
      - {type: GPS, sigma_xy: 0.05, history: 5}
transitions: []
initial:
  - {mode: monolith}
