# The comparison for RLlib's run on WiSE-GroundEffect-v0 (benchmarks/rllib.md): ppo.yml's section
# for the task without its imitation of the LQR (`pretrain:`), so that SB3 too learns from scratch,
# for the 2 M steps of RLlib's short run.
WiSE-GroundEffect-v0:
  n_envs: 256
  n_timesteps: !!float 2e6
  policy: MlpPolicy
  normalize: true
  n_steps: 64
  batch_size: 4096
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: !!float 3e-4
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
  eval_every: !!float 5e5
