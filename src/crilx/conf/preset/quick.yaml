# @package _global_
# The default: 3 tasks, 20 training demonstrations each, budgets sized for the seven-method, five-seed sweep on a
# 2-core CPU (two runs at a time, one torch thread each). Until fb4bb1d one seed was 57 run-minutes on an AVX-512
# AMD EPYC (about 143 min for five seeds) and about 1.5 times that on an AVX2-only one (about 215 min;
# experiments/quick_marker/sweep/NOTES.md); the replay settings below (four bias images, the predictor's skips, soft
# labels, 1000 predictor steps) add about 9-12 minutes to each cril and cril_vae run: the five-seed sweep at them
# took 235-278 min of two lanes on the AVX2-only machine by its runs' recorded walls, over the 3-hour aim
# (experiments/quick_replay/NOTES.md); with fits made once (crilx.train.fit_cache) a seed is 83-87 run-minutes
# against 102-105 on the same machine and day, about 214 min for five seeds (experiments/quick_replay/fit_cache/). Far
# below the paper's budgets:
# see preset=paper. The policy's 30 epochs come from the measured curve of single-task success against epochs in
# experiments/ceiling/; at batches of 16 they are about 1,800-2,200 updates a task over the same samples as 30 epochs
# at 32 (experiments/quick_batch16/: the seven-method, five-seed sweep at this preset, about 94 run-minutes a seed
# on the AVX2-only AMD EPYC with the fit cache, about 235 min for five seeds at two runs at a time, estimated from
# its runs' walls; measured by `make sweep` on a 2-core AVX-512 AMD EPYC: 102.5 min, experiments/quick_batch16/avx512/).
preset:
  name: quick
task_sequence:
  limit: 3
data:
  train_episodes: 20
  heldout_episodes: 5
  env:
    goal_marker: true   # reach's goal drawn over the gripper that covers it: reach alone 0.52 -> 0.79 with the
                        # version-5 expert, six seeds (experiments/ceiling/README.md, "The goal in view")
train:
  epochs: 30
  steps: null
  batch_size: 16  # twice the updates over the same samples, at no more cost a sample on the AVX2 AMD EPYC
                  # (experiments/ceiling/probes/batch_cost.txt): reach alone 0.79 -> 0.91 (six seeds,
                  # experiments/ceiling/README.md, "Batches of 16"); the offline model 0.940 -> 0.971, reach 0.86 ->
                  # 0.92, rehearsal 0.969 -> 0.980, cril 0.816 -> 0.829, five seeds, AVX2 AMD EPYC
                  # (experiments/quick_batch16/NOTES.md)
  curve_every: 100
  weight_average: 0.99  # end each stage on the moving average of the weights: steadies closed-loop success
                        # (experiments/quick/NOTES.md); every method alike
  offline_mix: sequential  # the offline model draws each task as often as rehearsal does over its three stages:
                           # 0.820 -> 0.940 success, reach 0.48 -> 0.86, five seeds, AVX2 AMD EPYC
                           # (experiments/quick_marker/NOTES.md, "The offline model's task mix")
budget:
  generator_steps: 200
  generator_batch: 32
  predictor_steps: 1000  # at 200 the imagined arm strays from the real one where reach's last moves are decided:
                         # cril 0.693 -> 0.816 success, reach 0.22 -> 0.45, five seeds, AVX2 AMD EPYC
                         # (experiments/replay/README.md, section 14); about 9 more minutes a cril run
  predictor_batch: 32
  video_clip: 16
  video_span: whole   # tdgr's MoCoGAN sees each demonstration whole and draws from a bias video (four group means at
                      # each of 16 phases): its replay stood still at the first pose before; tdgr 0.349 -> 0.824
                      # success, paired +0.476 [+0.430, +0.521], five seeds, AVX-512 AMD EPYC, the same step cost
                      # (experiments/quick_first_frames/tdgr_whole/NOTES.md); 40.4 MB kept against 22.7
  gan_width: 32
  gan_task_bias: true   # 200 critic steps draw noise without it (experiments/replay/README.md)
  gan_task_bias_modes: 4  # four bias images a task: one draws reach's first frames without a goal (section 10, 12)
  predictor_width: 32
  predictor_skips: true        # the U-Net's skips keep the arm whole through a rollout (section 9)
  predictor_rollout_steps: 4   # 20-step open-loop error below copying (experiments/replay/README.md)
  imagine_end: peak   # imagined trajectories end where p(stop) peaks (experiments/replay/README.md)
  soft_labels: true   # replay labelled with the previous policy's distribution: cril +0.104 paired (section 13);
                      # dgr and tdgr by the same rule
  predictor_weights: learned  # cril imagines each earlier task with the predictor as it was after that task's own
                              # stage (a copy a task, 11.5 MB): the reach replay before task 3 as sharp as before
                              # task 2; cril 0.800 -> 0.878 success, paired +0.078 [+0.003, +0.153], five seeds,
                              # AVX-512 AMD EPYC; 35.8 MB kept against rehearsal's 37.6
                              # (experiments/quick_first_frames/cril_predictor_learned/NOTES.md)
eval:
  episodes: 10          # after tasks 1 and 2
  final_episodes: 30    # after the last task: the headline figures
