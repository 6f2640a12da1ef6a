# @package _global_
# CRIL with the conditional VAE as first-frame generator: cheaper and stable on a CPU budget (a VAE is a valid
# DGR generator in the paper's terms); compare with +method=cril.
defaults:
  - /schema/method/cril_vae@method   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - override /replay: cril
  - override /generator: vae
  - override /predictor: encdec

method:
  name: cril_vae
