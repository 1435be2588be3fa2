# SAC on hydrofoil_env/Seakeeping-v0 (rl-zoo style; see ppo.yml for the key conventions).
hydrofoil_env/Seakeeping-v0:
  policy: MlpPolicy
  learning_rate: 3.0e-4
  buffer_size: 300000
  learning_starts: 5000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  policy_kwargs:
    net_arch: [64, 64]
    activation_fn: relu
  max_episode_steps: 1000
  env_kwargs:
    residual_scale: 0.25
    reward_weights:
      comfort: 3.0
      height: 0.25
