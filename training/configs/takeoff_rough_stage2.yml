# WiSE-TakeOffRough-v0, stage 2 of 2: go on from stage 1's kept policy
# (takeoff_rough_stage1.yml, out runs/takeoff-rough-stage1) on the task's own start, the learning
# rate falling from 1e-4 again, the best periodic evaluation kept: the shipped
# models/WiSE-TakeOffRough-v0 (`make train` runs both stages).
# Result (seed 4, 24 M steps, 4855 s shared): the kept evaluation, at 23 M steps, 23.4 % success
# with 23 % crashes on the 64 evaluation episodes (seeds 5000+, sea states drawn 0-3). On 128
# episodes per sea state from seed 10 000 (README, WiSE-TakeOffRough-v0;
# benchmarks/sea_state_takeoff_rough.md): 27 / 25 / 22 / 0 % success at sea states 0-3 with no
# crash up to sea state 2, against the PID's 21 / 18 / 16 / 0 %; 43.6-43.8 s to success against
# 47.4-47.9 s. On the task as drawn (sea state 0-3), 256 episodes from seed 10 000: 19.9 % success
# against the PID's 11.7 %.
#
#   python training/train.py --task WiSE-TakeOffRough-v0 --algo ppo \
#       --config training/configs/takeoff_rough_stage2.yml --out models/WiSE-TakeOffRough-v0 \
#       --seed 4 --threads 1 --torch-threads 1 --no-progress
WiSE-TakeOffRough-v0:
  n_envs: 256
  n_timesteps: !!float 2.4e7
  keep: best
  init_from: runs/takeoff-rough-stage1/model.zip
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
