# BO-MSC against the offline GA at the smoke budget (jobs/bo/README.md, Measured): the
# default run with the smoke training budget, the offline designer and 200 evaluation
# episodes; `lemca bo --config` takes it as its base (target and budget as given).
task: point-to-disk
cost_structure: CostlyGPS
target: 300                 # J_target: steps inside the disk out of 500
designer: offline
variant: ga+log             # ga+log | ga | refine-best+log | refine-latest+log | single-chat
# the synthesizer's settings (msc-ppo): tasks/<task>/budgets/<budget>.yaml; seeds per
# design, 0 = the budget's; monitor_input: task (here privileged, the paper) | observation | privileged
msc-ppo: {budget: smoke, seeds: 0}
generations: 17               # 10 seeds + 17 x 3 offspring = 61 evaluations
seed: 1                     # selection, proposals and training derive their streams from it
ga: {population: 20, offspring: 3, tournament: 5, inspirations: 3, explore: 0.2,
     validation_retries: 1}
evaluation: {episodes: 200, seed: 12345}
seeds: []                   # [] = every tasks/point-to-disk/seeds/*.yaml
executor:
  kind: local               # local | slurm (--executor overrides; not frozen)
  max_parallel: 0           # concurrent trainings; 0 = number of cores
  slurm: {partition: "", cpus_per_task: 2, mem: 4G, time: "04:00:00", extra: []}
