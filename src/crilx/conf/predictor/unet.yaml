# The paper's predictor with U-Net skip connections from each encoder level to the decoder level of the same
# resolution (crilx.models.predictor); everything else as encdec.
defaults:
  - /schema/predictor/unet@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: unet
steps: ${budget.predictor_steps}
batch_size: ${budget.predictor_batch}
base_channels: ${budget.predictor_width}
code_dim: 64
embed_dim: 64
residual: true
lr: 2.0e-4
input_noise: 0.0        # std of Gaussian noise on training inputs ([-1, 1] scale); see crilx.models.predictor
rollout_steps: ${budget.predictor_rollout_steps}   # predictions chained per training sequence; see crilx.models.predictor
