# finger-spin seed monolith from the paper's RF-DMC seed table: (q, h, n) = (A, 4, 60).
task: finger-spin
name: rayscan-A-h4-n60
rationale: |
  Monolith seed: one RayScan of quality A with 60 rays and history 4 in every step.
modes:
  monolith:
    sensors:
      - {type: RayScan, quality: A, nrays: 60, offset: 0.0, history: 4}
transitions: []
initial:
  - {mode: monolith}
