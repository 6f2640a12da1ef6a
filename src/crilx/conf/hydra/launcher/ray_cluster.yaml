# One crilx run per Ray task on a running Ray cluster (`ray start --head` first), through Hydra's Ray
# plugin (pip install -e '.[launchers]'). Each run asks for one GPU and the CPUs of its rollout workers.
defaults:
  - ray

ray:
  init:
    address: auto
  remote:
    num_gpus: 1
    num_cpus: 8
