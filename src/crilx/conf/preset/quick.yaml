# @package _global_
# The default: 3 tasks, 20 training demonstrations each, budgets sized so that the six-method, three-seed sweep
# fits a 2-core CPU (two runs at a time, one torch thread each). Far below the paper's budgets: see preset=paper.
preset:
  name: quick
task_sequence:
  limit: 3
data:
  train_episodes: 20
  heldout_episodes: 5
train:
  steps: 400
  epochs: null
  batch_size: 32
  curve_every: 50
budget:
  generator_steps: 200
  generator_batch: 32
  predictor_steps: 200
  predictor_batch: 32
  video_clip: 16
  gan_width: 32
  predictor_width: 32
eval:
  episodes: 10          # after tasks 1 and 2
  final_episodes: 30    # after the last task: the headline figures
