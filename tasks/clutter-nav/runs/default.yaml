# the paper's clutter-nav search at the lowest performance target (1/cpt90 >= 30, i.e.
# cpt90 <= 0.033, under the >= 80 % success constraint), from the 25 seed monoliths, with the
# paper's designer-loop hyperparameters. Designs are MPPI planners per mode: nothing is
# trained, every design is evaluated over `evaluation.episodes` random worlds (the paper's
# 1000; about an hour of 2 cores for the 25 seeds, see tasks/README.md), stopping early once
# a confidence bound settles feasibility (engine/eval/sequential.h).
task: clutter-nav
cost_structure: Default
target: 30
designer: auto              # auto | offline | llm
variant: ga+log
generations: 3
seed: 1
ga: {population: 20, offspring: 3, tournament: 5, inspirations: 3, explore: 0.2,
     validation_retries: 1}
evaluation: {episodes: 1000, seed: 12345, stop_early: {confidence: 0.95, look: 100}}
seeds: []                   # [] = every tasks/clutter-nav/seeds/*.yaml
executor:
  kind: local
  max_parallel: 0
  slurm: {partition: "", cpus_per_task: 1, mem: 1G, time: "00:30:00", extra: []}
