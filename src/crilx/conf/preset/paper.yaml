# @package _global_
# The paper's scale: 10 tasks, 100 demonstrations each, batch 1024; meant for a GPU. budget.scale=0.01 (say)
# shrinks its policy epochs, generator and predictor steps for a CPU check, keeping data, widths and batches.
preset:
  name: paper
task_sequence:
  limit: null
data:
  train_episodes: 100
  heldout_episodes: 10
train:
  epochs: ${scaled:800,${budget.scale}}   # the paper's 800 epochs at batch 1024 (over the new task's ~5000 frames: ~3900 updates)
  steps: null
  batch_size: 1024
  curve_every: 1000
budget:
  generator_steps: ${scaled:20000,${budget.scale}}
  generator_batch: 64
  predictor_steps: ${scaled:20000,${budget.scale}}
  predictor_batch: 256
  video_clip: 16
  gan_width: 64
  predictor_width: 64
eval:
  episodes: 20
  final_episodes: 50
  stop_threshold: 0.99  # 100 demonstrations a task make the policy confident everywhere, and at 0.9 it stops a few
                        # moves short: single-task checkpoints at 100 demonstrations, door-open 0.73 -> 0.90,
                        # drawer-open 0.90 -> 0.97, coffee-button 0.93 -> 1.00, sweep-into (closed hand, marker) 0.91
                        # -> 0.97, on the same resets; a higher threshold never turns a success into a failure
                        # (experiments/ceiling/README.md, "The stop rule at 100 demonstrations")
