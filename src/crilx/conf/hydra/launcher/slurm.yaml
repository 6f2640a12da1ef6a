# One crilx run per SLURM job, through Hydra's submitit plugin (pip install -e '.[launchers]').
# Sized for a paper-scale run: one GPU, the CPUs for its rollout workers, 12 hours. Override any key,
# e.g. hydra.launcher.partition=gpu hydra.launcher.account=myproject.
defaults:
  - submitit_slurm

timeout_min: 720
nodes: 1
tasks_per_node: 1
gpus_per_node: 1
cpus_per_task: 8
mem_gb: 32
array_parallelism: 32
max_num_timeout: 3     # a timed-out or preempted job is requeued; the run resumes from its last finished task
setup:
  - export WANDB_MODE=${oc.env:WANDB_MODE,offline}
