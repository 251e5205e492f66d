# PPO from scratch on WiSE-TakeOff-v1 with a curriculum of start states (no imitation; issue 11).
# The hard part of v1 is finding the rotation that lifts the hull off and then capturing the
# target +- 0.1 m band, which from rest come only after ~28 s through the hump, so that an episode
# leaves little time airborne to learn the capture in. So for most of training the start speed is
# drawn uniformly from 0-26 m/s: about a quarter of the episodes start past the hump, near
# lift-off, and spend most of their 50 s at speed or airborne, while the policy also learns to
# open the throttle from rest. 26 m/s is the top: a start at the static float attitude (all a
# take-off start can be) faster than ~27 m/s is thrown out of the water and falls back hard (the
# PID crashes 52 % of starts at 27-30 m/s and all at 30-34 m/s). The last stage is the task
# file's own start (null: [0, 6] m/s).
# Results (256 episodes, seeds 10000+; issue 11 asks >= 90 % on every training seed in <= 30 min):
#   seed 0, this curriculum at 20 M steps (1360 s): 83.2 % success, 0.4 % crash, 42.3 s to success
#   seed 1, 24 M steps (1398 s): 0 % (hops along the surface at 32-36 m/s, never clear for good)
#   seed 2, 24 M steps (1239 s): 100 %, 0 % crash, 39.7 s to success
#   seeds 3 and 4, 24 M steps (971 and 1015 s, two at once): 0 % in the periodic evaluation (seed 3
#   never leaves the water; seed 4 flies, height RMSE 0.52 m, never in the band)
# So it learns the take-off sooner than ppo.yml's plain 40 M steps (success from ~14-16 M steps
# where it succeeds), but not reliably: 3 of 5 seeds fail.
# Tried before (seed 0, 0 % success on the suite either way): fast starts only first (18-26,
# then 8-26, 0-26 m/s) learned to idle at rest, a regime it had never seen, and to hop and
# crash at speed (0 % on every start range at 8 M steps); 0-26 m/s for 6 M steps then 0-16 and
# null from 10 M steps learned to run through the hump and fly, but not to settle in the band
# within 16 M steps (height RMSE 0.74 m, pitch 6.9 deg RMS).
# Each stage's `start` replaces fields of the task file's [start] (`WiseVecEnv.set_start`);
# `until` is in timesteps. The PPO hyperparameters are those of ppo.yml's WiSE-TakeOff-v1.
#
#   python training/train.py --task WiSE-TakeOff-v1 --algo ppo --config training/configs/curriculum_v1.yml \
#       --out runs/cv1-seed0 --seed 0 --no-progress
WiSE-TakeOff-v1:
  n_envs: 256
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
  learning_rate: !!float 3e-4
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
  eval_every: !!float 2e6
