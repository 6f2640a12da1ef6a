# Task-conditional WGAN-GP (DCGAN-shaped generator and critic), as in the paper; sampled from EMA weights.
defaults:
  - /schema/generator/wgangp@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: wgangp
steps: ${budget.generator_steps}      # critic steps (n_critic of them per generator step)
batch_size: ${budget.generator_batch}
z_dim: 100
base_channels: ${budget.gan_width}
lambda_gp: 10.0
n_critic: 5
gp_samples: null        # penalise this many interpolates of each batch (null: all, the paper's); speed only
lr: 2.0e-4
betas: [0.0, 0.9]
critic_norm: layer
conditioning: projection
batch_std: none         # the critic sees each task's feature spread in a batch: none (the paper's), mean, features
ema_decay: 0.999
augment: []             # differentiable augmentation of what the critic sees: color, translation, cutout
task_bias: ${budget.gan_task_bias}   # a per-task output-bias image set from the task's mean real frame
task_bias_modes: ${budget.gan_task_bias_modes}   # K bias images a task, means of K groups of its real frames
