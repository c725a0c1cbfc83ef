task: point-to-disk
name: braking-two-mode
rationale: |
  Sense coarse sectors far out, switch sensing off inside the disk.
modes:
  approach:
    sensors:
      - {type: SectorRadar, sectors: 8, offset: 0.0, bands: [0.05, 0.2, 0.5],
         sigma_theta: 0.0, sigma_r: 0.0, history: 1}
  inside:
    sensors: []
transitions:
  - {from: approach, to: inside, when: "r < 0.01"}
  - {from: inside, to: approach, when: "r >= 0.01"}
initial:
  - {mode: inside, when: "r < 0.01"}
  - {mode: approach}
