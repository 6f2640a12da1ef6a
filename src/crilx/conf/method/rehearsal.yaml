# @package _global_
defaults:
  - override /replay: rehearsal

method:
  name: rehearsal
