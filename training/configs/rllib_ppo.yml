# PPO on RLlib's new API stack (training/rllib_ppo.py), per task id. The keys are RLlib's own:
# `env_runners` and `training` are the keyword arguments of PPOConfig().env_runners(...) and
# .training(...); `model` those of DefaultModelConfig, plus two of the script's module
# (WisePPOTorchRLModule): `log_std_init`, the initial log std (with `free_log_std: true`), and
# `ortho_init`, SB3's orthogonal initialisation; `env_config` the environment's arguments;
# `normalize: true` is SB3's VecNormalize: observations through RLlib's MeanStdFilter env-to-module
# connector, rewards through the script's ScaleRewards learner connector.
# gym_env_vectorize_mode is always "vector_entry_point" (set by the script): each EnvRunner builds
# one WiseVectorEnv of num_envs_per_env_runner craft, stepped by one call into the core.
# The numbers are training/configs/ppo.yml's (SB3): 256 craft x 64 steps per update, minibatches
# of 4096, 5 epochs, the same learning rate, discount, GAE lambda, clip and gradient clip, a
# [64, 64] tanh MLP for the policy and another for the value, a free log std starting at -1.
WiSE-GroundEffectRough-v0:
  timesteps: !!float 3e6
  normalize: true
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
    # As SB3's PPO: no KL penalty, no clipping of the value loss.
    use_kl_loss: false
    vf_clip_param: !!float 1e6
  model:
    fcnet_hiddens: [64, 64]
    fcnet_activation: tanh
    vf_share_layers: false
    free_log_std: true
    log_std_init: -1.0
    ortho_init: true

WiSE-GroundEffect-v0:
  timesteps: !!float 3e6
  normalize: true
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
    # As SB3's PPO: no KL penalty, no clipping of the value loss.
    use_kl_loss: false
    vf_clip_param: !!float 1e6
  model:
    fcnet_hiddens: [64, 64]
    fcnet_activation: tanh
    vf_share_layers: false
    free_log_std: true
    log_std_init: -1.0
    ortho_init: true
