# PPO on RLlib's new API stack (training/rllib_ppo.py), per task id. The keys are RLlib's own:
# `env_runners` and `training` are the keyword arguments of PPOConfig().env_runners(...) and
# .training(...); `model` those of DefaultModelConfig; `env_config` the environment's arguments.
# gym_env_vectorize_mode is always "vector_entry_point" (set by the script): each EnvRunner builds
# one WiseVectorEnv of num_envs_per_env_runner craft, stepped by one call into the core.
# The numbers follow training/configs/ppo.yml's (SB3): 256 craft x 64 steps per update, minibatches
# of 4096, 5 epochs, the same learning rate, discount, GAE lambda and clip.
WiSE-GroundEffectRough-v0:
  timesteps: !!float 3e6
  env_config:
    randomize: {}
  env_runners:
    num_envs_per_env_runner: 256
  training:
    train_batch_size_per_learner: 16384
    minibatch_size: 4096
    num_epochs: 5
    lr: !!float 3e-4
    gamma: 0.99
    lambda_: 0.95
    clip_param: 0.2
    entropy_coeff: 0.0
    vf_loss_coeff: 0.5
    grad_clip: 0.5
    # As SB3's PPO: no KL penalty, no clipping of the value loss (returns reach tens). Unlike SB3's
    # run there is no VecNormalize and the initial action std is 1 (SB3: exp(-1)); 2 M steps did
    # not learn the task, with this gradient clip or without (benchmarks/rllib.md).
    use_kl_loss: false
    vf_clip_param: !!float 1e6
  model:
    fcnet_hiddens: [64, 64]
    fcnet_activation: tanh
    vf_share_layers: false

WiSE-GroundEffect-v0:
  timesteps: !!float 3e6
  env_runners:
    num_envs_per_env_runner: 256
  training:
    train_batch_size_per_learner: 16384
    minibatch_size: 4096
    num_epochs: 5
    lr: !!float 3e-4
    gamma: 0.99
    lambda_: 0.95
    clip_param: 0.2
    entropy_coeff: 0.0
    vf_loss_coeff: 0.5
    grad_clip: 0.5
    # As SB3's PPO: no KL penalty, no clipping of the value loss (returns reach tens). Unlike SB3's
    # run there is no VecNormalize and the initial action std is 1 (SB3: exp(-1)); 2 M steps did
    # not learn the task, with this gradient clip or without (benchmarks/rllib.md).
    use_kl_loss: false
    vf_clip_param: !!float 1e6
  model:
    fcnet_hiddens: [64, 64]
    fcnet_activation: tanh
    vf_share_layers: false
