# MSC-PPO budget "paper": the paper's hyperparameter table, RF-DMC column, verbatim (Table
# "MSC-PPO hyperparameters across tasks"; two seeds per design, appendix RF-DMC "Experimental
# Setup"). The evaluation cadence is not in the paper: every 25 batches on 1024 held-out
# episodes (tasks/rf-dmc/README.md).
rollout: {envs: 8192, steps: 24, distill_steps: 32, minibatch: 1024}
epochs: {critic: 5, actor: 2, monitor: 3}
batches: {stage1: 500, stage2: 200, stage3: 200}
networks:
  actor: {depth: 4, width: 512}
  critic: {depth: 4, width: 512}
  monitor: {depth: 4, width: 512}
  value_bins: 255
  value_support: 20.0
ppo: {gamma: 0.99, gae_lambda: 0.95, clip: 0.2, entropy: 1.0e-3}
optimizer: {lr: 5.0e-4, beta1: 0.9, beta2: 0.999, weight_decay: 1.0e-4, grad_clip: 10.0}
schedule: {actor_warmup: 1000, actor_cooldown: 1000, critic_warmup: 1000, monitor_warmup: 100}
evaluation: {every: 25, episodes: 1024}
seeds: 2
shaping_k: 0.0
