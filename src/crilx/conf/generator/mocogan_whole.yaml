# MoCoGAN whose video critic sees each demonstration whole (16 frames evenly spaced from its first to its last, not
# 16 consecutive ones), with a bias video where the preset gives GANs a task bias: the task's mean frame at each of
# the 16 phases (crilx.models.mocogan, crilx.models.mocogan_nets.TaskBiasVideo). Every other setting, the budget
# included, is mocogan's; generator=mocogan with budget.video_span=whole is the same.
defaults:
  - /schema/generator/mocogan_whole@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - mocogan
  - _self_

name: mocogan_whole
clip_span: whole
