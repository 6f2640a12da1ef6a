# @package _global_
# The default: 3 tasks, 20 training demonstrations each, budgets for a 2-core CPU.
preset:
  name: quick
task_sequence:
  limit: 3
data:
  train_episodes: 20
  heldout_episodes: 5
train:
  steps: 1500
  batch_size: 64
  curve_every: 100
budget:
  generator_steps: 1500
  generator_batch: 32
  predictor_steps: 2000
  predictor_batch: 64
  video_steps: 1000
  video_batch: 8
  video_clip: 16
  gan_width: 32
  predictor_width: 32
  video_width: 16
eval:
  episodes: 10
