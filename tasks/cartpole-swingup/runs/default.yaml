# the paper's cartpole-swingup search (appendix RF-DMC): the RayScan cost model, J_target 650, on the
# cpu training budget, seeded with the 11 monoliths. Start it with
#   lemca generation --run artifacts/cartpole-swingup --gen 0 --config tasks/cartpole-swingup/runs/default.yaml
# (generation 0 is 11 designs x 2 training seeds; --executor slurm spreads them over a cluster).
task: cartpole-swingup
cost_structure: RayScan
target: 650                 # J_target: returns out of 1000 (dense reward in [0, 1] per step)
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
seeds: []                   # [] = every tasks/cartpole-swingup/seeds/*.yaml
executor:
  kind: local
  max_parallel: 0           # 0 = one one-thread training per core; side by side each ran within
                            # 0-20 % of its CPU time, where TBB inside one training scales 1.6-1.9x
                            # (tasks/rf-dmc/README.md, "1 -> 2 threads")
  slurm: {partition: "", cpus_per_task: 2, mem: 4G, time: "04:00:00", extra: []}
