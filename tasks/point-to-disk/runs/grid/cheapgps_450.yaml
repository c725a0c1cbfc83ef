# one cell of the paper's point-to-disk experiment grid (both cost structures x J_target in
# {200, 300, 450}, 8 generations): CheapGPS at J_target 450. Run all six with `make grid`
# (scripts/run_grid.sh; EXECUTOR=slurm sends the trainings to Slurm).
task: point-to-disk
cost_structure: CheapGPS
target: 450                 # J_target: steps inside the disk out of 500
designer: auto              # auto | offline | llm
variant: ga+log             # ga+log | ga | refine-best+log | refine-latest+log | single-chat
# the synthesizer's settings (msc-ppo): tasks/<task>/budgets/<budget>.yaml; seeds per
# design, 0 = the budget's; monitor_input: task (here privileged, the paper) | observation | privileged
msc-ppo: {budget: cpu, seeds: 0}
generations: 8              # --gen when it is not given
seed: 1                     # selection, proposals and training derive their streams from it
ga: {population: 20, offspring: 3, tournament: 5, inspirations: 3, explore: 0.2,
     validation_retries: 1}
evaluation: {episodes: 1000, seed: 12345}
seeds: []                   # [] = every tasks/point-to-disk/seeds/*.yaml
executor:
  kind: local               # local | slurm (--executor overrides; not frozen)
  max_parallel: 0           # concurrent trainings; 0 = number of cores
  slurm: {partition: "", cpus_per_task: 2, mem: 4G, time: "04:00:00", extra: []}
