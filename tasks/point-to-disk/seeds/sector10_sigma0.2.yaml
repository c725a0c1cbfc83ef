# point-to-disk seed monolith from the paper's seed table: SectorRadar(s=10, sigma_theta=0.2).
task: point-to-disk
name: sector10_sigma0.2
rationale: |
  Monolith seed: one SectorRadar with 10 sectors (bearing noise 0.2 rad, no radial bands)
  in every step.
modes:
  monolith:
    sensors:
      - {type: SectorRadar, sectors: 10, offset: 0.0, bands: [], sigma_theta: 0.2, sigma_r: 0.0,
         history: 1}
transitions: []
initial:
  - {mode: monolith}
