# @package _global_
defaults:
  - /schema/method/tdgr@method   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - override /replay: tdgr
  - override /generator: mocogan

method:
  name: tdgr
