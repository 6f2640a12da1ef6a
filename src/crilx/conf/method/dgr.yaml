# @package _global_
defaults:
  - /schema/method/dgr@method   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - override /replay: dgr
  - override /generator: wgangp

method:
  name: dgr
