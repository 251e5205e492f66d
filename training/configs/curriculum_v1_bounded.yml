# WiSE-TakeOff-v1 from scratch: curriculum_v1.yml with the Gaussian's mean bounded to the action
# box (policy: BoundedMeanPolicy, wise_gym.policies: tanh on the mean; issue 11). Why: the failing
# seeds of curriculum_v1_anneal.yml hold throttle and elevator means of 1.5-2.5, so every sample is
# clipped to full throttle and PPO gets no gradient to bring them back.
# Results (training seeds 0-4, seven trainings and a build at once on two cores): 0 % at every
# periodic evaluation (64 episodes, seeds 5000+) to 20 M steps on seeds 0-2 and to 8 M on seeds
# 3-4 (stopped there). The means stay inside the box, but sit at its edge (tanh saturated) with
# full throttle held all the same: the saturation was a symptom of the trap, not its cause.
#
#   python training/train.py --task WiSE-TakeOff-v1 --config training/configs/curriculum_v1_bounded.yml \
#       --out runs/bounded/seed0 --seed 0 --no-progress --threads 1 --torch-threads 1
WiSE-TakeOff-v1:
  n_envs: 256
  n_timesteps: !!float 2.4e7
  curriculum:
    - until: !!float 1.4e7
      start: {speed_range_ms: [0.0, 26.0]}
    - until: null
      start: null
  policy: BoundedMeanPolicy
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
