# @package _global_
defaults:
  - /schema/method/rehearsal@method   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - override /replay: rehearsal

method:
  name: rehearsal
