# MSC-PPO budget "smoke": seconds per design, for tests and the end-to-end check. It runs every
# stage and writes every artifact; it learns next to nothing (episodes are 1000 steps).
rollout: {envs: 64, steps: 16, distill_steps: 16, minibatch: 512}
epochs: {critic: 1, actor: 1, monitor: 1}
batches: {stage1: 4, stage2: 2, stage3: 2}
networks:
  actor: {depth: 2, width: 32}
  critic: {depth: 2, width: 64}
  monitor: {depth: 2, width: 32}
  value_bins: 255
  value_support: 20.0
ppo: {gamma: 0.99, gae_lambda: 0.95, clip: 0.2, entropy: 1.0e-3}
optimizer: {lr: 1.0e-3, beta1: 0.9, beta2: 0.999, weight_decay: 1.0e-4, grad_clip: 10.0}
schedule: {actor_warmup: 2, actor_cooldown: 0, critic_warmup: 2, monitor_warmup: 1}
evaluation: {every: 4, episodes: 4}
seeds: 1
shaping_k: 0.0
