# SAC hyperparameters per task, in RL Zoo form (the shipped policies are PPO: training/configs/ppo.yml).
WiSE-GroundEffect-v0:
  n_envs: 16
  n_timesteps: !!float 5e5
  policy: MlpPolicy
  normalize: true
  learning_rate: !!float 3e-4
  buffer_size: 300000
  batch_size: 256
  learning_starts: 5000
  train_freq: 1
  gradient_steps: 4
  gamma: 0.99
  tau: 0.005
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
  eval_every: !!float 1e5

WiSE-TakeOff-v0:
  n_envs: 16
  n_timesteps: !!float 1e6
  policy: MlpPolicy
  normalize: true
  learning_rate: !!float 3e-4
  buffer_size: 500000
  batch_size: 256
  learning_starts: 10000
  train_freq: 1
  gradient_steps: 4
  gamma: 0.999
  tau: 0.005
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
  eval_every: !!float 2e5
