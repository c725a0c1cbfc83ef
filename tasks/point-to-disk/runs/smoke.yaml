# a seconds-long run for tests and a quick look at the pipeline: the smoke training budget
# (not a quality setting), three seeds, two offspring per generation, few evaluation
# episodes. Always the offline designer, so tests never need an LLM.
task: point-to-disk
cost_structure: CostlyGPS
target: 300
designer: offline
variant: ga+log
# the synthesizer's settings (msc-ppo): tasks/<task>/budgets/<budget>.yaml; seeds per
# design, 0 = the budget's; monitor_input: task (here privileged, the paper) | observation | privileged
msc-ppo: {budget: smoke}
generations: 1
seed: 7
ga: {population: 20, offspring: 2, tournament: 5, inspirations: 3, explore: 0.2,
     validation_retries: 1}
evaluation: {episodes: 16, seed: 12345}
seeds: [seeds/sector3.yaml, seeds/sector10_sigma0.2.yaml, seeds/gps_0.01.yaml]
executor:
  kind: local
  max_parallel: 0
  slurm: {partition: "", cpus_per_task: 1, mem: 1G, time: "00:10:00", extra: []}
