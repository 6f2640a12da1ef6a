# Local files only (metrics.jsonl, results.json).
defaults:
  - /schema/logger/none@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: none
