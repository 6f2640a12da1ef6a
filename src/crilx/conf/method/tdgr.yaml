# @package _global_
defaults:
  - override /replay: tdgr
  - override /generator: mocogan

method:
  name: tdgr
