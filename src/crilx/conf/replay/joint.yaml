# The offline model: one training stage on all tasks' data at once (alpha_ideal of the Omega metrics).
defaults:
  - /schema/replay/joint@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: joint
