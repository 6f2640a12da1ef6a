# The paper's action- and task-conditioned encoder-decoder next-frame predictor (MSE loss).
defaults:
  - /schema/predictor/encdec@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: encdec
steps: ${budget.predictor_steps}
batch_size: ${budget.predictor_batch}
base_channels: ${budget.predictor_width}
code_dim: 64
embed_dim: 64
residual: true
lr: 2.0e-4
input_noise: 0.0        # std of Gaussian noise on training inputs ([-1, 1] scale); see crilx.models.predictor
rollout_steps: ${budget.predictor_rollout_steps}   # predictions chained per training sequence; see crilx.models.predictor
anchor: ${budget.predictor_anchor}   # the first frame blended back in where nothing moves; see crilx.models.predictor
anchor_mask_weight: 0.0 # weight of the anchor's mask loss: taught to blend only where the target is the first frame;
                        # see crilx.models.predictor
skips: ${budget.predictor_skips}   # U-Net skip connections (the unet option); see crilx.models.predictor
motion_weight: 0.0      # extra weight on the squared error of pixels that move (the arm); see crilx.models.predictor
gdl_weight: 0.0         # weight of the image-gradient difference loss beside the squared error (sharper edges); see
                        # crilx.models.predictor
from_first: false       # every frame drawn from the first frame and the net move since it; see crilx.models.predictor
net_move: false         # the net move since the first frame read beside the current frame; see crilx.models.predictor
weight_average: 0.0     # decay of the weights' moving average a fit ends on (0: off); see crilx.models.predictor
