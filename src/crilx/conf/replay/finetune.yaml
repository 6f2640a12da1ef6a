# No replay: task t is learned from its own demonstrations only (the lower bound).
defaults:
  - /schema/replay/finetune@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: finetune
