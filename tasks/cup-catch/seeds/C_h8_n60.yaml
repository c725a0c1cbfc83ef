# cup-catch seed monolith from the paper's RF-DMC seed table: (q, h, n) = (C, 8, 60).
task: cup-catch
name: rayscan-C-h8-n60
rationale: |
  Monolith seed: one RayScan of quality C with 60 rays and history 8 in every step.
modes:
  monolith:
    sensors:
      - {type: RayScan, quality: C, nrays: 60, offset: 0.0, history: 8}
transitions: []
initial:
  - {mode: monolith}
