task: point-to-disk
name: detector-inside
rationale: |
  Four radar sectors with a band edge at the disk bring the point in; inside the disk only a
  one-sector detector of r < 0.01 stays on, so the inner mode's monitor sees when the point
  drifts out. (The offline designer's g003_o2 of a G=3 run with its blind inner mode replaced
  by the detector.)
modes:
  monolith:
    sensors:
      - {type: SectorRadar, sectors: 4, offset: -2.01, bands: [0.01], sigma_theta: 0,
         sigma_r: 0, history: 1}
  r_low:
    sensors:
      - {type: SectorRadar, sectors: 1, bands: [0.01]}
transitions:
  - {from: monolith, to: r_low, when: "r < 0.01"}
  - {from: r_low, to: monolith, when: "r >= 0.01"}
initial:
  - {mode: r_low, when: "r < 0.01"}
  - {mode: monolith}
