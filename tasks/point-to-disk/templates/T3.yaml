# BO-MSC template T3 (paper appendix "BO-MSC", table of templates): 2 modes. The approach
# mode senses bearing with s_approach sectors and 5 radial band edge(s) d_j; below the
# innermost edge d1 the inner mode takes over, minimal: an s_inner-sector radar, no band
# (the monitors read the privileged polar state, not a band). 7 free parameters.
template: T3
task: point-to-disk
rationale: two modes, the approach mode with 5 radial band edge(s)
parameters:
  s_approach: {int: [1, 16]}
  s_inner: {int: [1, 16]}
  d1: {real: [0.005, 1.0], log: true}
  d2: {real: [0.005, 1.0], log: true}
  d3: {real: [0.005, 1.0], log: true}
  d4: {real: [0.005, 1.0], log: true}
  d5: {real: [0.005, 1.0], log: true}
ordered: [[d1, d2, d3, d4, d5]]
design: |
  task: point-to-disk
  name: T3
  rationale: BO-MSC template T3 (5 band edge(s) in the approach mode), parameters set by BayesOpt.
  modes:
    approach:
      sensors:
        - {type: SectorRadar, sectors: ${s_approach}, bands: [${d1}, ${d2}, ${d3}, ${d4}, ${d5}]}
    inner:
      sensors:
        - {type: SectorRadar, sectors: ${s_inner}, bands: []}
  transitions:
    - {from: approach, to: inner, when: "r < ${d1}"}
    - {from: inner, to: approach, when: "r >= ${d1}"}
  initial:
    - {mode: inner, when: "r < ${d1}"}
    - {mode: approach}
