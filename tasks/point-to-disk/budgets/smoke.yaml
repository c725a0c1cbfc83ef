# MSC-PPO budget "smoke": a few seconds per design, for tests. Small enough to be quick,
# large enough that a GPS design learns to reach the disk (potential shaping k = 1).
rollout: {envs: 256, steps: 32, distill_steps: 32, minibatch: 2048}
epochs: {critic: 2, actor: 2, monitor: 1}
batches: {stage1: 30, stage2: 8, stage3: 4}
networks:
  actor: {depth: 2, width: 32}
  critic: {depth: 2, width: 64}
  monitor: {depth: 2, width: 32}
  value_bins: 255
  value_support: 20.0
ppo: {gamma: 0.99, gae_lambda: 0.95, clip: 0.2, entropy: 1.0e-3}
optimizer: {lr: 1.0e-3, beta1: 0.9, beta2: 0.999, weight_decay: 1.0e-4, grad_clip: 10.0}
schedule: {actor_warmup: 10, actor_cooldown: 0, critic_warmup: 10, monitor_warmup: 4}
evaluation: {every: 10, episodes: 32}
seeds: 1
shaping_k: 1.0
