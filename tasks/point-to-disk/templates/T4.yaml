# BO-MSC template T4 (paper appendix "BO-MSC", table of templates): 3 modes, the approach
# split into two nested modes. far (s_far sectors, edge d3) hands over to near below d3;
# near (s_near sectors, edges d1 < d2 < d3) brakes and hands over to inner below d1; inner
# (s_inner sectors, no band: the paper keeps the inner mode minimal, and the monitors read the
# privileged polar state). 6 free parameters.
template: T4
task: point-to-disk
rationale: three modes, two nested approach modes
parameters:
  s_far: {int: [1, 16]}
  s_near: {int: [1, 16]}
  s_inner: {int: [1, 16]}
  d1: {real: [0.005, 1.0], log: true}
  d2: {real: [0.005, 1.0], log: true}
  d3: {real: [0.005, 1.0], log: true}
ordered: [[d1, d2, d3]]
design: |
  task: point-to-disk
  name: T4
  rationale: BO-MSC template T4 (two nested approach modes), parameters set by BayesOpt.
  modes:
    far:
      sensors:
        - {type: SectorRadar, sectors: ${s_far}, bands: [${d3}]}
    near:
      sensors:
        - {type: SectorRadar, sectors: ${s_near}, bands: [${d1}, ${d2}, ${d3}]}
    inner:
      sensors:
        - {type: SectorRadar, sectors: ${s_inner}, bands: []}
  transitions:
    - {from: far, to: near, when: "r < ${d3}"}
    - {from: near, to: far, when: "r >= ${d3}"}
    - {from: near, to: inner, when: "r < ${d1}"}
    - {from: inner, to: near, when: "r >= ${d1}"}
  initial:
    - {mode: inner, when: "r < ${d1}"}
    - {mode: near, when: "r < ${d3}"}
    - {mode: far}
