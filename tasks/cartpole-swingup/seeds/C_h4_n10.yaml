# cartpole-swingup seed monolith from the paper's RF-DMC seed table: (q, h, n) = (C, 4, 10).
task: cartpole-swingup
name: rayscan-C-h4-n10
rationale: |
  Monolith seed: one RayScan of quality C with 10 rays and history 4 in every step.
modes:
  monolith:
    sensors:
      - {type: RayScan, quality: C, nrays: 10, offset: 0.0, history: 4}
transitions: []
initial:
  - {mode: monolith}
