# The paper's policy: convs 16/32/64/128 (kernels 5,5,3,3, max-pool after each), FC 256 -> 64 -> 7.
defaults:
  - /schema/policy/cnn@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - augment: paper              # the paper's augmentations (conf/policy/augment/paper.yaml)
  - _self_

name: cnn
channels: [16, 32, 64, 128]
kernels: [5, 5, 3, 3]
hidden: [256, 64]
