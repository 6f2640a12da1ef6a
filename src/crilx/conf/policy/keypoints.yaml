# Spatial-softmax keypoints: convs 32/64/64 (the first at stride 2, no pooling), 32 keypoints, FC 256 -> 64 -> 7.
defaults:
  - /schema/policy/keypoints@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: keypoints
channels: [32, 64, 64]
kernels: [5, 3, 3]
strides: [2, 1, 1]
keypoints: 32
hidden: [256, 64]
augment:
  erasing_p: 0.5
  erasing_scale: [0.02, 0.1]
  jitter: 0.05
  noise_std: 0.02
  blur_p: 0.3
  blur_sigma: [0.1, 1.0]
