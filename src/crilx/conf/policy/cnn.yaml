# The paper's policy: convs 16/32/64/128 (kernels 5,5,3,3, max-pool after each), FC 256 -> 64 -> 7.
defaults:
  - /schema/policy/cnn@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: cnn
channels: [16, 32, 64, 128]
kernels: [5, 5, 3, 3]
hidden: [256, 64]
augment:
  erasing_p: 0.5        # random erasing: probability per image
  erasing_scale: [0.02, 0.1]
  jitter: 0.05          # colour jitter strength (brightness, contrast, saturation)
  noise_std: 0.02       # Gaussian noise on [-1, 1] images
  blur_p: 0.3           # Gaussian blur probability per image
  blur_sigma: [0.1, 1.0]
