# @package _global_
defaults:
  - override /replay: finetune

method:
  name: finetune
