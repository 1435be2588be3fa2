# PPO on hydrofoil_env/Seakeeping-v0 (rl-zoo style: one block per environment id).
# Keys are PPO constructor arguments, plus: policy_kwargs (activation_fn by name), env_kwargs
# (HydrofoilSB3VecEnv / gym.make keyword arguments) and max_episode_steps [agent steps].
# Override any of them with `hydrofoil-train --set key=value` (dotted keys reach nested ones,
# e.g. --set env_kwargs.reward_weights.comfort=4 --set policy_kwargs.net_arch=[32,32]).
hydrofoil_env/Seakeeping-v0:
  policy: MlpPolicy
  learning_rate: 3.0e-4
  n_steps: 256            # per sub-env; one update every n_steps * n_envs env steps
  batch_size: 256
  n_epochs: 10
  gamma: 0.99             # 100-step (5 s) horizon: several wave encounters
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  policy_kwargs:
    net_arch: [64, 64]
    activation_fn: tanh
    log_std_init: -1.5
  max_episode_steps: 1000   # 50 s at 20 Hz
  env_kwargs:
    residual_scale: 0.25
    reward_weights:         # comfort-heavy: the acceleration term dominates the height term
      comfort: 3.0
      height: 0.25
