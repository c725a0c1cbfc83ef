# the paper's cup-catch search (appendix RF-DMC): the RayScan cost model, J_target 700, on the
# cpu training budget, seeded with the 11 monoliths. Start it with
#   lemca generation --run artifacts/cup-catch --gen 0 --config tasks/cup-catch/runs/default.yaml
# (generation 0 is 11 designs x 2 training seeds; --executor slurm spreads them over a cluster).
task: cup-catch
cost_structure: RayScan
target: 700                 # J_target: steps with the ball in the cup out of 1000
designer: auto              # auto | offline | llm
variant: ga+log
# the synthesizer's settings (msc-ppo): tasks/<task>/budgets/<budget>.yaml; seeds per
# design, 0 = the budget's; monitor_input: task (its default) | observation | privileged
msc-ppo: {budget: cpu, seeds: 0}
generations: 10             # the paper's run length
seed: 1
ga: {population: 20, offspring: 3, tournament: 5, inspirations: 3, explore: 0.2,
     validation_retries: 1}
evaluation: {episodes: 1000, seed: 12345}
seeds: []                   # [] = every tasks/cup-catch/seeds/*.yaml
executor:
  kind: local
  max_parallel: 0           # 0 = one one-thread training per core; side by side each ran within
                            # 0-20 % of its CPU time, where TBB inside one training scales 1.6-1.9x
                            # (tasks/rf-dmc/README.md, "1 -> 2 threads")
  slurm: {partition: "", cpus_per_task: 2, mem: 4G, time: "04:00:00", extra: []}
