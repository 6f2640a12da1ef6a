# Trajectory DGR: whole generated state trajectories (video generator) labelled by the previous policy.
defaults:
  - /schema/replay/tdgr@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: tdgr
soft_labels: ${budget.soft_labels}     # label replayed frames with the previous policy's distribution over the actions (distillation)
