# The paper's CNN with two coordinate input channels (CoordConv): same convs, pooling and head.
defaults:
  - /schema/policy/coordconv@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - cnn                               # the paper's layers and augmentation
  - _self_

name: coordconv
