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
# gamma 0.998 (a 25 s horizon) and GAE lambda 0.98: from the hump at ~19 m/s the lift-off is
# 10-15 s away, beyond the 5 s horizon of gamma 0.99, so with 0.99 the seconds saved by running
# through the hump and rotating were invisible and 3 of 5 training seeds settled on the water.
# Results (256 episodes, seeds 10000+, `scripts/multiseed.py --population 2`,
# benchmarks/multiseed_takeoff_v1.md), ten training seeds:
#   8 of 10 learn it: seeds 0, 1, 3, 6, 7, 8 100 %, seed 4 96.9 %, seed 9 78.9 %, 34.8-43.7 s to
#   success (the PID: 99.6 %, 48.8 s); seeds 2 and 5: 0 % (seed 2 runs through the hump and skims
#   at 44 m/s nose down, never rotating; seed 5 stays on the water). IQM over the 10 runs 96.0 %
#   [49.5, 100].
#   Two runs trained side by side, the better on 64 validation episodes (seeds 5000+) kept: 5 of 5
#   such trials 96.9-100 %, IQM 100 % [97.9, 100]; validation never kept the worse run of a trial
#   on the suite. 24 M steps: about 12 min alone on this 2-core machine (724 s), 11-12 min each for
#   two at once (660 and 697 s), so a trial of two takes about 12 min; 991-1661 s here for the ten
#   runs, trained with other work on the machine.
# With gamma 0.99 (this file before): 83 / 0 / 100 / 0 / 0 % over seeds 0-4
# (benchmarks/curriculum_takeoff_v1.md).
# Each stage's `start` replaces fields of the task file's [start] (`WiseVecEnv.set_start`);
# `until` is in timesteps. The other PPO hyperparameters are those of ppo.yml's WiSE-TakeOff-v1.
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
  gamma: 0.998
  gae_lambda: 0.98
  learning_rate: !!float 3e-4
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
  eval_every: !!float 2e6
