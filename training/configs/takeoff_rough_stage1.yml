# WiSE-TakeOffRough-v0, stage 1 of 2: fine-tune the calm take-off v1's policy
# (models/WiSE-TakeOff-v1, `make train`) on the rough task (sea state 0-3, wind, sensors' noise
# and delay, randomised craft), with the start curriculum of curriculum_v1.yml plus airborne
# starts: to 8 M steps 30 % of the episodes start trimmed in level flight at 37-42 m/s within
# 0.2 m of their target, the rest on the water at 0-26 m/s, so that holding the band through
# turbulence and the sensors' noise is practised from the first updates; then the task's start.
# Learning rate falling from 1e-4 (a fine-tune), gamma 0.998 as the calm policy was trained with,
# and the best periodic evaluation kept.
# Result (seed 3, 16 M steps, 910 s): the calm policy flown as it is succeeds in 9.4 % of the
# evaluation's episodes with 58 % crashes (its hops off the water become impacts over waves);
# the kept evaluation, at 14 M steps, 20.3 % with 26.6 % crashes.
#
#   python training/train.py --task WiSE-TakeOffRough-v0 --algo ppo \
#       --config training/configs/takeoff_rough_stage1.yml --out runs/takeoff-rough-stage1 \
#       --seed 3 --threads 1 --torch-threads 1 --no-progress
WiSE-TakeOffRough-v0:
  n_envs: 256
  n_timesteps: !!float 1.6e7
  keep: best
  init_from: models/WiSE-TakeOff-v1/model.zip
  curriculum:
    - until: !!float 8e6
      start: {speed_range_ms: [0.0, 26.0], airborne: {fraction: 0.3, speed_range_ms: [37.0, 42.0], height_offset_m: 0.2}}
    - until: null
      start: null
  policy: MlpPolicy
  normalize: true
  n_steps: 128
  batch_size: 8192
  n_epochs: 5
  gamma: 0.998
  gae_lambda: 0.98
  learning_rate: lin_1e-4
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
  eval_every: !!float 1e6
