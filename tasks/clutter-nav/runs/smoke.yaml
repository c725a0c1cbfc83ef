# a short clutter-nav run for tests and a quick look at the pipeline: three cheap seed
# monoliths, two offspring per generation, few evaluation episodes (not a quality setting).
# Always the offline designer, so tests never need an LLM.
task: clutter-nav
cost_structure: Default
target: 30                  # 1/cpt90 target (cpt90 <= 0.033), with success >= 0.8
designer: offline
variant: ga+log
generations: 1
seed: 7
ga: {population: 20, offspring: 2, tournament: 5, inspirations: 3, explore: 0.2,
     validation_retries: 1}
evaluation: {episodes: 16, seed: 12345}
seeds: [seeds/q00_cost0.25.yaml, seeds/q04_cost2.688.yaml, seeds/q06_cost3.475.yaml]
executor:
  kind: local
  max_parallel: 0
  slurm: {partition: "", cpus_per_task: 1, mem: 1G, time: "00:10:00", extra: []}
