# @package _global_
defaults:
  - /schema/method/joint@method   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - override /replay: joint

method:
  name: joint
