# Spatial-softmax keypoints: convs 32/64/64 (the first at stride 2, no pooling), 32 keypoints, FC 256 -> 64 -> 7.
defaults:
  - /schema/policy/keypoints@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - augment: paper                    # the paper's augmentations (conf/policy/augment/paper.yaml)
  - _self_

name: keypoints
channels: [32, 64, 64]
kernels: [5, 3, 3]
strides: [2, 1, 1]
keypoints: 32
hidden: [256, 64]
