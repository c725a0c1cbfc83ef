# MSC-PPO budget "cpu-v1": the first 2-core scaling of the paper's RF-DMC column, the default
# until 2026-12-24 (every RF-DMC table labelled cpu-v1 was trained with it; kept so they stay
# reproducible). 1024 envs x 32 steps per batch, minibatch 2048, 250 / 50 / 50 batches (11.5 M
# env steps per seed), epochs 3 / 2 / 2, actor and monitor 3 x 64, critic 3 x 256.
rollout: {envs: 1024, steps: 32, distill_steps: 32, minibatch: 2048}
epochs: {critic: 3, actor: 2, monitor: 2}
batches: {stage1: 250, stage2: 50, stage3: 50}
networks:
  actor: {depth: 3, width: 64}
  critic: {depth: 3, width: 256}
  monitor: {depth: 3, width: 64}
  value_bins: 255
  value_support: 20.0
ppo: {gamma: 0.99, gae_lambda: 0.95, clip: 0.2, entropy: 1.0e-3}
optimizer: {lr: 5.0e-4, beta1: 0.9, beta2: 0.999, weight_decay: 1.0e-4, grad_clip: 10.0}
schedule: {actor_warmup: 200, actor_cooldown: 200, critic_warmup: 100, monitor_warmup: 10}
evaluation: {every: 25, episodes: 128}
seeds: 2
shaping_k: 0.0
