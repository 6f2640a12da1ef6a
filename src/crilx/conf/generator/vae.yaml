# Task-conditional convolutional VAE: a cheaper, stable alternative generator.
defaults:
  - /schema/generator/vae@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: vae
steps: ${budget.generator_steps}
batch_size: ${budget.generator_batch}
z_dim: 64
base_channels: ${budget.gan_width}
beta: 1.0
lr: 1.0e-3
