# PPO hyperparameters per task, in RL Zoo form.
WiSE-GroundEffect-v0:
  n_envs: 256
  n_timesteps: !!float 3e6
  # With the lattice-fitted ground effect the craft is not height-stable above 39 m/s (README,
  # "Ground effect and stability at cruise"): from scratch, PPO keeps full throttle and settles
  # into flying nose-up on the water or fast and low (5 seeds: IQM 57 % success). Start from
  # imitation of the LQR baseline (DAgger, 4 passes of 300 k states), then improve with PPO.
  pretrain:
    controller: lqr
    steps: !!float 3e5
    iterations: 4
    epochs: 5
    learning_rate: !!float 1e-3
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

WiSE-GroundEffectRough-v0:
  n_envs: 256
  n_timesteps: !!float 5e6
  # From scratch (the LQR, thrown by the sensors' delay, is no teacher here): the ground-effect
  # task's hyperparameters without imitation, on the task's sea, wind and sensors with the craft
  # file's craft (`randomize: {}`). Trained on the randomised craft itself, seed 0 stalled at 19 %
  # success after 5 M steps and 23 % after 10 M; trained on the nominal craft it holds 77 % of
  # the randomised task's episodes (README, WiSE-TakeOffRough-v0 and WiSE-GroundEffectRough-v0).
  env_kwargs:
    randomize: {}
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
  eval_every: !!float 1e6

WiSE-TakeOff-v0:
  n_envs: 256
  n_timesteps: !!float 2e6
  # The take-off is a long exploration problem (30 s of full throttle through the hump before
  # lift-off): start from imitation of the PID baseline (DAgger, 4 passes of 300 k states),
  # then improve on it with PPO.
  pretrain:
    controller: pid
    steps: !!float 3e5
    iterations: 4
    epochs: 5
    learning_rate: !!float 1e-3
  policy: MlpPolicy
  normalize: true
  n_steps: 128
  batch_size: 8192
  n_epochs: 5
  gamma: 0.999        # the task's shaping discount: a 60 s episode at 20 Hz
  gae_lambda: 0.98
  learning_rate: !!float 1e-4
  clip_range: 0.1
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-2.0)"
  eval_every: !!float 5e5

WiSE-TakeOff-v1:
  n_envs: 256
  n_timesteps: !!float 4e7
  # From scratch: no imitation, no curriculum, no prior on the actions. The task's costs pull
  # through the hump (a second on the water costs less at speed) and out of the water (a second
  # airborne costs less than one on the water), so the policy's own exploration finds the
  # take-off. gamma 0.99: a 5 s horizon is enough for costs paid every second.
  policy: MlpPolicy
  normalize: true
  n_steps: 128
  batch_size: 8192
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: !!float 3e-4
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
  eval_every: !!float 4e6

WiSE-Landing-v0:
  n_envs: 256
  n_timesteps: !!float 1e7
  # From imitation of the PID landing sequence (DAgger, 4 passes of 300 k states), then PPO with a
  # narrow exploration (log_std_init -3) and a falling learning rate; the policy kept is the
  # periodic evaluation's best (keep: best). Seed 0: the imitation succeeds in 31 % of the
  # evaluation's episodes (sea states 0-3 drawn), and PPO never bettered it in 10 M steps (22 % at
  # 2 M, 9-14 % after; with log_std_init -1 it fell to 0 % and 78 % crashes at 1 M), so the policy
  # kept, and shipped, is the imitation's. It lands cleanly in 37 / 34 / 36 / 0 % of the episodes
  # at sea states 0-3 against the PID sequence's 17 / 23 / 31 / 0 % on the same episodes (README,
  # WiSE-Landing-v0). From scratch, the same PPO landed in 3-5 % after 10 M steps.
  pretrain:
    controller: pid
    steps: !!float 3e5
    iterations: 4
    epochs: 5
    learning_rate: !!float 1e-3
  keep: best
  policy: MlpPolicy
  normalize: true
  n_steps: 64
  batch_size: 4096
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: lin_1e-4
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-3.0)"
  eval_every: !!float 1e6
