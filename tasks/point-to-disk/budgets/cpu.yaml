# MSC-PPO budget "cpu" (the default): the paper's recipe scaled to a 2-core machine (about
# 1.5 minutes of 2 cores per seed on point-to-disk); choices and measurements in engine/rl/README.md.
rollout: {envs: 1024, steps: 32, distill_steps: 32, minibatch: 1024}
epochs: {critic: 3, actor: 2, monitor: 1}
batches: {stage1: 40, stage2: 20, stage3: 20}
networks:
  actor: {depth: 3, width: 64}
  critic: {depth: 3, width: 256}
  monitor: {depth: 3, width: 64}
  value_bins: 255
  value_support: 20.0
ppo: {gamma: 0.99, gae_lambda: 0.95, clip: 0.2, entropy: 1.0e-3}
optimizer: {lr: 5.0e-4, beta1: 0.9, beta2: 0.999, weight_decay: 1.0e-4, grad_clip: 10.0}
schedule: {actor_warmup: 200, actor_cooldown: 200, critic_warmup: 100, monitor_warmup: 10}
evaluation: {every: 5, episodes: 256}
seeds: 2
shaping_k: 1.0
