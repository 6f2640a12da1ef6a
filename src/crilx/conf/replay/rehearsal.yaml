# Keep every real demonstration of the tasks learned so far (the upper bound; breaks the storage constraint).
defaults:
  - /schema/replay/rehearsal@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: rehearsal
