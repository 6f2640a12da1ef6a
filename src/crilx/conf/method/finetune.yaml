# @package _global_
defaults:
  - /schema/method/finetune@method   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - override /replay: finetune

method:
  name: finetune
