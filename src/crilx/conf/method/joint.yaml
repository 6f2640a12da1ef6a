# @package _global_
defaults:
  - override /replay: joint

method:
  name: joint
