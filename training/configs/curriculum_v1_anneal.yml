# WiSE-TakeOff-v1 from scratch: curriculum_v1.yml with exploration that fades (issue 11). The
# entropy bonus falls linearly from 0.01 to 0 and the learning rate from 3e-4 to 0 over the 24 M
# steps (RL Zoo's lin_<value>; train.py sets PPO's ent_coef by a callback), and the policy kept is
# the periodic evaluation's best (keep: best; 64 episodes on seeds 5000+, apart from the suite).
# The idea: a bonus early to leave the water (seed 1 of curriculum_v1.yml never does; with a
# constant ent_coef 0.005 it did, 85.5 % of the suite, while seed 0 then failed), none left for
# the hold.
# Results (training seeds 0-2 at once, --threads 1 --torch-threads 1; benchmarks/curriculum_takeoff_v1.md):
#   seed 2: 73 % (evaluation) at 8 M steps, kept 89 % at 22 M; the suite: 90.2 %, 40.3 s to success
#   seeds 0 and 1: 0 % at every evaluation to 20 and 22 M steps (stopped there): seed 0 flies
#   without holding the band, seed 1 skims at 34 m/s; both hold full throttle to the end.
# So no more reliable than without the schedules.
#
#   python training/train.py --task WiSE-TakeOff-v1 --config training/configs/curriculum_v1_anneal.yml \
#       --out runs/anneal/seed0 --seed 0 --no-progress --threads 1 --torch-threads 1
WiSE-TakeOff-v1:
  n_envs: 256
  keep: best
  n_timesteps: !!float 2.4e7
  curriculum:
    - until: !!float 1.4e7
      start: {speed_range_ms: [0.0, 26.0]}
    - until: null
      start: null
  policy: MlpPolicy
  normalize: true
  n_steps: 128
  batch_size: 8192
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  clip_range: 0.2
  ent_coef: lin_0.01
  max_grad_norm: 0.5
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
  eval_every: !!float 2e6
