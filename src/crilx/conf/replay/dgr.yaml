# Original DGR: independent generated states labelled by the previous policy.
defaults:
  - /schema/replay/dgr@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: dgr
# null (the framework's parity rule): per earlier task as many images as a trajectory method replays frames,
# i.e. new-task demonstrations x that task's mean demonstration length. An integer k replays k images per
# new-task demonstration instead; the paper's setting is 10 (`replay.sample_factor=10`).
sample_factor: null
soft_labels: ${budget.soft_labels}     # label replayed states with the previous policy's distribution over the actions (distillation)
