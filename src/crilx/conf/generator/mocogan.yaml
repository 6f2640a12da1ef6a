# MoCoGAN-style video generator (content code + GRU motion codes, image and video critics), for tdgr.
# Same budget rule as the first-frame WGAN-GP (steps, frames per step, width, optimiser, EMA): the methods differ
# in what they generate, not in how much their GANs are trained. `batch_size` counts real frames per critic
# update: the image critic scores that many single frames, the video critic as many frames in clips.
defaults:
  - /schema/generator/mocogan@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: mocogan
steps: ${budget.generator_steps}
batch_size: ${budget.generator_batch}
gen_base: ${budget.gan_width}
critic_base: ${budget.gan_width}
clip_len: ${budget.video_clip}
clip_span: ${budget.video_span}   # contiguous (MoCoGAN's) or whole demonstrations (crilx.models.mocogan)
lr: 2.0e-4
betas: [0.0, 0.9]
n_critic: 5
gp_lambda: 10.0
ema_decay: 0.999
task_bias: ${budget.gan_task_bias}   # a per-task output-bias image set from the task's mean real frame
task_bias_modes: ${budget.gan_task_bias_modes}   # K bias images a task, means of K groups of its real frames
