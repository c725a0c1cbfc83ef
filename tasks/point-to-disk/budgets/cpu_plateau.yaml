# MSC-PPO budget "cpu_plateau": cpu with stage I going on while it still improves (the plateau
# rule, engine/rl/budget.h), for designs still learning at cpu's 40 batches (the GPS monoliths); up
# to 2.5x the time of cpu. Measured in engine/rl/README.md (The plateau rule).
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
plateau: {segment: 20, min_gain: 3.0, max_stage1: 100}
seeds: 2
shaping_k: 1.0
