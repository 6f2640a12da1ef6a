# The paper's policy augmentations, shared by every policy option (crilx.train.augment).
erasing_p: 0.5        # random erasing: probability per image
erasing_scale: [0.02, 0.1]
jitter: 0.05          # colour jitter strength (brightness, contrast, saturation)
noise_std: 0.02       # Gaussian noise on [-1, 1] images
blur_p: 0.3           # Gaussian blur probability per image
blur_sigma: [0.1, 1.0]
shift: 0              # random shift in pixels, off in the paper's settings (4 measured worse: experiments/ceiling)
