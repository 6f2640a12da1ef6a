# The paper's simulation sequence; the preset keeps the first `limit` tasks.
defaults:
  - /schema/task_sequence/metaworld10@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: metaworld
tasks: [reach-v3, button-press-v3, drawer-open-v3, door-open-v3, sweep-v3, push-v3, sweep-into-v3,
        coffee-button-v3, faucet-open-v3, window-open-v3]
limit: null
