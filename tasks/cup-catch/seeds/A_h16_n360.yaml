# cup-catch seed monolith from the paper's RF-DMC seed table: (q, h, n) = (A, 16, 360).
task: cup-catch
name: rayscan-A-h16-n360
rationale: |
  Monolith seed: one RayScan of quality A with 360 rays and history 16 in every step.
modes:
  monolith:
    sensors:
      - {type: RayScan, quality: A, nrays: 360, offset: 0.0, history: 16}
transitions: []
initial:
  - {mode: monolith}
