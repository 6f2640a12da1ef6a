# Your own demonstrations, brought in with `crilx-data import SRC --task NAME`; list their names here or override
# with task_sequence.tasks=[a,b,c].
defaults:
  - /schema/task_sequence/imported@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: imported
tasks: []
limit: null
