# cartpole-swingup seed monolith from the paper's RF-DMC seed table: (q, h, n) = (B, 4, 180).
task: cartpole-swingup
name: rayscan-B-h4-n180
rationale: |
  Monolith seed: one RayScan of quality B with 180 rays and history 4 in every step.
modes:
  monolith:
    sensors:
      - {type: RayScan, quality: B, nrays: 180, offset: 0.0, history: 4}
transitions: []
initial:
  - {mode: monolith}
