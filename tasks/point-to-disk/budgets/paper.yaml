# MSC-PPO budget "paper": the paper's hyperparameter table for point-to-disk, verbatim
# (Table "MSC-PPO hyperparameters across tasks"). The evaluation cadence is not in the paper:
# every 10 batches on 1024 held-out episodes (engine/rl/README.md).
rollout: {envs: 32768, steps: 16, distill_steps: 32, minibatch: 4096}
epochs: {critic: 3, actor: 1, monitor: 1}
batches: {stage1: 100, stage2: 100, stage3: 100}
networks:
  actor: {depth: 3, width: 64}
  critic: {depth: 3, width: 256}
  monitor: {depth: 3, width: 64}
  value_bins: 255
  value_support: 20.0
ppo: {gamma: 0.99, gae_lambda: 0.95, clip: 0.2, entropy: 1.0e-3}
optimizer: {lr: 5.0e-4, beta1: 0.9, beta2: 0.999, weight_decay: 1.0e-4, grad_clip: 10.0}
schedule: {actor_warmup: 1000, actor_cooldown: 1000, critic_warmup: 1000, monitor_warmup: 100}
evaluation: {every: 10, episodes: 1024}
seeds: 3
shaping_k: 0.0
