# point-to-disk seed monolith from the paper's seed table: SectorRadar(s=3, sigma_theta=0.8).
task: point-to-disk
name: sector3_sigma0.8
rationale: |
  Monolith seed: one SectorRadar with 3 sectors (bearing noise 0.8 rad, no radial bands)
  in every step.
modes:
  monolith:
    sensors:
      - {type: SectorRadar, sectors: 3, offset: 0.0, bands: [], sigma_theta: 0.8, sigma_r: 0.0,
         history: 1}
transitions: []
initial:
  - {mode: monolith}
