# @package _global_
# Tiny budgets for tests and CI: 2 tasks, 3 training demonstrations each; well under a minute per method on 2 cores.
preset:
  name: smoke
task_sequence:
  limit: 2
data:
  train_episodes: 3
  heldout_episodes: 2
train:
  steps: 60
  epochs: null
  batch_size: 32
  curve_every: 20
budget:
  generator_steps: 40
  generator_batch: 16
  predictor_steps: 40
  predictor_batch: 32
  video_clip: 13
  video_span: whole   # the quick preset's clips, so the tests run its path end to end
  gan_width: 16
  gan_task_bias: true
  predictor_width: 16
  predictor_rollout_steps: 4
  imagine_end: peak   # imagined trajectories end where p(stop) peaks (experiments/replay/README.md)
eval:
  episodes: 1
  final_episodes: 1
  workers: 1            # one episode per task: worker start-up would cost more than it saves
