# cup-catch seed monolith from the paper's RF-DMC seed table: (q, h, n) = (E, 8, 3).
task: cup-catch
name: rayscan-E-h8-n3
rationale: |
  Monolith seed: one RayScan of quality E with 3 rays and history 8 in every step.
modes:
  monolith:
    sensors:
      - {type: RayScan, quality: E, nrays: 3, offset: 0.0, history: 8}
transitions: []
initial:
  - {mode: monolith}
