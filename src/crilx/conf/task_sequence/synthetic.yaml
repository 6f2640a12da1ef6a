# Images drawn in code: a dot to chase on a coloured background per task. For tests and quick checks of the loop.
defaults:
  - /schema/task_sequence/synthetic@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: synthetic
tasks: [synth-red, synth-green, synth-blue, synth-yellow]
limit: null
