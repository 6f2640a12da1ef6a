# @package _global_
defaults:
  - override /replay: cril
  - override /generator: wgangp
  - override /predictor: encdec

method:
  name: cril
