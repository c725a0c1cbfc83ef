# MSC-PPO budget "cpu" (the default): the RF-DMC column scaled to 2 cores by measured A/B
# trainings (tasks/rf-dmc/README.md "Budgets"). 1024 envs x 32 steps per batch, the paper's
# minibatch 1024, 300 / 50 / 50 batches (12.8 M env steps per seed), epochs critic 3 / actor 4
# / monitor 2, actor and critic 3 x 128, monitor 3 x 64, warm-up and cool-off lengths scaled
# to our optimizer-step counts; and an auxiliary loss (not in the paper): each actor also
# predicts the normalised privileged state from its scans, at weight 2. Against cpu-v2 (the
# same without it): cartpole C_h4_n10 454.1 -> 796.4.
rollout: {envs: 1024, steps: 32, distill_steps: 32, minibatch: 1024}
epochs: {critic: 3, actor: 4, monitor: 2}
batches: {stage1: 300, stage2: 50, stage3: 50}
networks:
  actor: {depth: 3, width: 128}
  critic: {depth: 3, width: 128}
  monitor: {depth: 3, width: 64}
  value_bins: 255
  value_support: 20.0
ppo: {gamma: 0.99, gae_lambda: 0.95, clip: 0.2, entropy: 1.0e-3}
optimizer: {lr: 5.0e-4, beta1: 0.9, beta2: 0.999, weight_decay: 1.0e-4, grad_clip: 10.0}
schedule: {actor_warmup: 800, actor_cooldown: 800, critic_warmup: 400, monitor_warmup: 10}
evaluation: {every: 25, episodes: 128}
aux: {state: 2.0}
seeds: 2
shaping_k: 0.0
