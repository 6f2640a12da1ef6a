# @package _global_
# The paper's ten tasks in its order on a 2-core CPU: the quick preset's budgets per task (20 training
# demonstrations, 30 policy epochs, 200 generator and predictor steps at width 32, the GANs' task bias), with
# fewer closed-loop episodes after the intermediate tasks so that 55 task evaluations stay a small share of a
# run: 5 episodes a task after tasks 1-9, 30 after the last (the headline figures).
preset:
  name: ten
task_sequence:
  limit: null
data:
  train_episodes: 20
  heldout_episodes: 5
train:
  epochs: 30
  steps: null
  batch_size: 32
  curve_every: 200
budget:
  generator_steps: 200
  generator_batch: 32
  predictor_steps: 200
  predictor_batch: 32
  video_clip: 16
  gan_width: 32
  gan_task_bias: true
  predictor_width: 32
  predictor_rollout_steps: 4   # 20-step open-loop error below copying (experiments/replay/README.md)
  imagine_end: argmax # the rule of the sweep recorded in experiments/ten (commit c5f35e6); quick and smoke: peak
eval:
  episodes: 5           # after tasks 1-9
  final_episodes: 30    # after the last task
