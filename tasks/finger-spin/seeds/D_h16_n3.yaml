# finger-spin seed monolith from the paper's RF-DMC seed table: (q, h, n) = (D, 16, 3).
task: finger-spin
name: rayscan-D-h16-n3
rationale: |
  Monolith seed: one RayScan of quality D with 3 rays and history 16 in every step.
modes:
  monolith:
    sensors:
      - {type: RayScan, quality: D, nrays: 3, offset: 0.0, history: 16}
transitions: []
initial:
  - {mode: monolith}
