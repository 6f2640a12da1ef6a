# @package _global_
defaults:
  - /schema/method/cril@method   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - override /replay: cril
  - override /generator: wgangp
  - override /predictor: encdec

method:
  name: cril
