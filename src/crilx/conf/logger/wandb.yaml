# Weights & Biases; offline unless you set logger.mode=online. metrics.jsonl is written in every case.
defaults:
  - /schema/logger/wandb@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: wandb
project: crilx
entity: null
mode: offline
dir: null               # defaults to the run dir
