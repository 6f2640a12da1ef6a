# The paper's predictor with U-Net skip connections from each encoder level to the decoder level of the same
# resolution (crilx.models.predictor); every setting is encdec's.
defaults:
  - /schema/predictor/unet@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - encdec
  - _self_

name: unet
skips: true
