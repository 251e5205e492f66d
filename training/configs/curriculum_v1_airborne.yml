# PPO from scratch on WiSE-TakeOff-v1 with a start-speed curriculum and airborne starts, a reverse
# curriculum (Florensa et al. 2017): to 16 M steps, 30 % of the episodes start trimmed in level
# flight at 37-42 m/s within 0.2 m of their target (`[start] airborne`), the rest on the water at
# 0-26 m/s as in curriculum_v1.yml; then the task file's own start. The idea: meet the end of the
# task (holding the band) from the first updates, so that the value of getting clear of the water
# is known before the run through the hump finds it.
# Results over training seeds 0-4 (five runs at once on two cores, 32 M steps each, 2571-2652 s
# of wall time per run so shared; benchmarks/curriculum_takeoff_v1.md): it does not make the
# take-off reliable, 0 % of the suite on all five. Seed 0 reached 78 % of the periodic evaluation
# at 28 M steps and lost it by 32 M; seed 1 flies without holding the band; seeds 2-4 never leave
# the water (stuck on the hump at full throttle, nose up). The airborne starts are held; the run
# through the hump and the rotation are not learned any better: the same traps as without them.
#
#   python training/train.py --task WiSE-TakeOff-v1 --algo ppo --config training/configs/curriculum_v1_airborne.yml \
#       --out runs/air-seed0 --seed 0 --threads 1 --torch-threads 1 --no-progress
WiSE-TakeOff-v1:
  n_envs: 256
  n_timesteps: !!float 3.2e7
  curriculum:
    - until: !!float 1.6e7
      start: {speed_range_ms: [0.0, 26.0], airborne: {fraction: 0.3, speed_range_ms: [37.0, 42.0], height_offset_m: 0.2}}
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
  eval_every: !!float 4e6
