# @package _global_
defaults:
  - override /replay: dgr
  - override /generator: wgangp

method:
  name: dgr
