# MSC-PPO budget "cpu" (the default): the paper's recipe scaled to a 2-core machine; choices and
# measurements in engine/rl/README.md ("The cpu budget"). Departures from the paper's table:
# 1024 x 32 steps per batch (the paper: 32768 x 16), a critic of 3 x 128 (the paper: 3 x 256;
# 2.5x faster per batch at the same J), stage I of 40 batches that goes on in segments of 20
# while the best evaluation J still gains >= 3, up to 160 (the plateau rule: the noisy-GPS
# monoliths keep learning, the others stop at 40), and potential shaping (shaping_k, not in
# the paper: without it the GPS monoliths learn nothing in 40 batches, J 0.0 against 397.5).
rollout: {envs: 1024, steps: 32, distill_steps: 32, minibatch: 1024}
epochs: {critic: 3, actor: 2, monitor: 1}
batches: {stage1: 40, stage2: 20, stage3: 20}
networks:
  actor: {depth: 3, width: 64}
  critic: {depth: 3, width: 128}
  monitor: {depth: 3, width: 64}
  value_bins: 255
  value_support: 20.0
ppo: {gamma: 0.99, gae_lambda: 0.95, clip: 0.2, entropy: 1.0e-3}
optimizer: {lr: 5.0e-4, beta1: 0.9, beta2: 0.999, weight_decay: 1.0e-4, grad_clip: 10.0}
schedule: {actor_warmup: 200, actor_cooldown: 200, critic_warmup: 100, monitor_warmup: 10}
evaluation: {every: 5, episodes: 256}
plateau: {segment: 20, min_gain: 3.0, max_stage1: 160}
seeds: 2
shaping_k: 1.0
