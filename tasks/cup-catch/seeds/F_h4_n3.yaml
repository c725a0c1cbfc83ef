# cup-catch seed monolith from the paper's RF-DMC seed table: (q, h, n) = (F, 4, 3).
task: cup-catch
name: rayscan-F-h4-n3
rationale: |
  Monolith seed: one RayScan of quality F with 3 rays and history 4 in every step.
modes:
  monolith:
    sensors:
      - {type: RayScan, quality: F, nrays: 3, offset: 0.0, history: 4}
transitions: []
initial:
  - {mode: monolith}
