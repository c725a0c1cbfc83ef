# BO-MSC template T1 (paper appendix "BO-MSC", table of templates): 2 modes. The approach
# mode senses bearing with s_approach sectors and 1 radial band edge(s) d_j; below the
# innermost edge d1 the inner mode takes over, minimal: an s_inner-sector radar, no band
# (the monitors read the privileged polar state, not a band). 3 free parameters.
template: T1
task: point-to-disk
rationale: two modes, the approach mode with 1 radial band edge(s)
parameters:
  s_approach: {int: [1, 16]}
  s_inner: {int: [1, 16]}
  d1: {real: [0.005, 1.0], log: true}
design: |
  task: point-to-disk
  name: T1
  rationale: BO-MSC template T1 (1 band edge(s) in the approach mode), parameters set by BayesOpt.
  modes:
    approach:
      sensors:
        - {type: SectorRadar, sectors: ${s_approach}, bands: [${d1}]}
    inner:
      sensors:
        - {type: SectorRadar, sectors: ${s_inner}, bands: []}
  transitions:
    - {from: approach, to: inner, when: "r < ${d1}"}
    - {from: inner, to: approach, when: "r >= ${d1}"}
  initial:
    - {mode: inner, when: "r < ${d1}"}
    - {mode: approach}
