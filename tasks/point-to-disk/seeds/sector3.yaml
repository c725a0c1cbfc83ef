# point-to-disk seed monolith from the paper's seed table: SectorRadar(s=3).
task: point-to-disk
name: sector3
rationale: |
  Monolith seed: one SectorRadar with 3 sectors (bearing noise 0.0 rad, no radial bands)
  in every step.
modes:
  monolith:
    sensors:
      - {type: SectorRadar, sectors: 3, offset: 0.0, bands: [], sigma_theta: 0.0, sigma_r: 0.0,
         history: 1}
transitions: []
initial:
  - {mode: monolith}
