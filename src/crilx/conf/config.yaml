# Root config. Choose a method with +method=NAME (finetune, rehearsal, dgr, tdgr, cril, joint);
# budgets come from preset=smoke|quick|paper (quick is the default).
defaults:
  - crilx_schema
  - policy: cnn
  - replay: finetune
  - generator: null
  - predictor: null
  - task_sequence: metaworld10
  - logger: wandb
  - _self_
  - preset: quick

seed: 0
device: auto            # auto | cpu | cuda
threads: 0              # torch intra-op threads; 0 = leave torch's default
sweep: ${preset.name}   # runs are written to ${out_root}/<sweep>/<method>/seed=<seed>
out_root: multirun
progress: true
fit_cache: ${out_root}/.fit_cache  # fits whose every input matches an earlier one's are loaded, not made again: the
                                   # same figures, less time (crilx.train.fit_cache); null: every fit computed

data:
  root: ${oc.env:CRILX_DATA,${oc.env:HOME}/.cache/crilx/demos}
  seed: 0               # demonstration seed, shared by every run seed so a sweep collects once
  train_episodes: 20
  heldout_episodes: 5
  split_seed: 0
  workers: 2
  dart_noise: 0.0       # DART: chance that an expert's move is replaced by a random other move during collection,
                        # its decision kept as the label (crilx.data.collect); 0: the paper's clean demonstrations
  env:
    settle_steps: 20
    frame_size: 64
    camera: topview
    shadows: false
    reflections: false
    msaa_samples: 0     # anti-aliasing; off: 2.4x faster under OSMesa, and the reach goal is still 4-6 pixels
    goal_marker: false  # draw the goal site (green) over the arm that hides it; reach's decisive frames need it
    object_marker: false  # draw the task's object (blue) over the arm that hides it: push, sweep, sweep-into
    forward_at_reset: true  # the first frame draws this episode's goal and object, not an earlier one's (crilx.sim.env)
    grip: open          # the fingers' constant effort: open on every task (the paper's), or task: closed on push, sweep
                        # and sweep-into, a 3 cm pushing face that forgives a centimetre of aim (crilx.sim.grip)

train:
  epochs: 100           # policy budget per task: passes over the new task's demonstrations (same for every method)
  steps: null           # or a fixed number of updates per task instead (then epochs: null)
  batch_size: 64
  lr: 1.0e-3
  lr_schedule: constant # the lr through each stage's updates: constant, or cosine (to 0 at the stage's end;
                        # crilx.train.lr_schedule)
  curve_every: 100      # held-out accuracy on all learned tasks every K steps (forgetting curve)
  channels_last: false  # NHWC policy and batches (faster convolutions on CPU and GPU)
  bf16: false           # policy forward under bf16 autocast; only where bf16 is native (AMX, AVX-512 BF16, a GPU)
  weight_average: 0.0   # d > 0: each stage ends with the policy set to the moving average of its weights (decay d)
  offline_mix: balanced # how the offline model's one stage mixes its tasks: balanced (each 1/t of every batch, the
                        # paper's) or sequential (each task as many samples as over a sequential run; crilx.continual)

# Generative-replay budgets; the preset sets them, components read them. One rule for every generator, frame or
# video: a step is one critic (or, for a VAE, one optimiser) update on `generator_batch` real frames, at base width
# `gan_width`; a video generator's clips of `video_clip` frames count towards that batch (32 frames = 2 clips of 16).
budget:
  generator_steps: 1000
  generator_batch: 32
  predictor_steps: 1000
  predictor_batch: 64
  video_clip: 16        # frames per clip the video critic sees (>= 13)
  video_span: contiguous  # what such a clip is: contiguous (MoCoGAN's: that many consecutive frames) or whole (each
                          # demonstration at that many evenly spaced frames, a task bias then a bias video;
                          # crilx.models.mocogan)
  gan_width: 64         # base channels of the image generators and critics (the paper's 64)
  gan_task_bias: false  # GAN generators add a per-task output-bias image set from the task's mean real frame
                        # (crilx.models.wgangp): the scene from the first step, for budgets of a few hundred steps
  gan_task_bias_modes: 1  # with gan_task_bias: K bias images a task, the means of K groups of its real frames
  predictor_width: 64
  predictor_rollout_steps: 1  # the predictor learns from runs of this many chained transitions, its predictions
                              # fed back (crilx.models.predictor); 1: single transitions, the paper's
  predictor_anchor: false  # the predictor also reads each episode's first frame and blends it back in where nothing
                           # moves (crilx.models.predictor); false: the paper's
  predictor_skips: false  # U-Net skip connections in the paper's predictor (predictor=unet is the same with them
                          # always on; crilx.models.predictor); false: the paper's
  soft_labels: false    # cril, dgr and tdgr label their replay with the previous policy's distribution over the moves,
                        # not its likeliest one (distillation; the replay group's soft_labels); false: the paper's
  imagine_end: argmax   # where cril's imagined trajectories end: argmax (the paper's: the first frame the policy
                        # says stop on, else the cap), peak (else where p(stop) peaks, labelled stop) or
                        # peak_move (ends there too, stop only where said; crilx.replay.cril)
  imagine_leg_cap: false  # an imagined trajectory also ends, with stop, where a move would run longer in a row than
                          # any of the task's demonstrations runs it (crilx.replay.cril.end_on_leg_cap); false: the paper's
  predictor_weights: previous  # whose next frames cril imagines an earlier task with: previous (the paper's: the
                               # predictor after the last stage) or learned (a copy of it as it was at the end of that
                               # task's own stage, one a task, counted in memory; replay.predictor_weights,
                               # crilx.replay.cril)
  replay_steps_per: stage  # generator and predictor steps are a stage's (the paper's), or each task's that the
                           # models hold after the stage (task: k x the steps once they must draw k tasks;
                           # crilx.replay.generative.STEP_RULES)
  scale: 1.0            # multiplies the step budgets a preset writes as ${scaled:N,${budget.scale}} (the paper
                        # preset's epochs, generator and predictor steps), at least 1 step: a CPU check of preset=paper

eval:
  episodes: 10          # closed-loop rollouts per learned task after each intermediate task; 0: none there
  final_episodes: 30    # after the last task: the figures the report leads with (30: a standard error <= 0.09);
                        # both 0 turn closed-loop evaluation off
  workers: 2
  seed: 1000            # evaluation resets are drawn apart from the demonstrations'
  stop_threshold: 0.9   # in closed loop the policy stops only when p(stop) >= this, else makes its likeliest move;
                        # null: plain argmax. Success is Meta-World's flag either way (crilx.eval.success)
  gifs: true

hydra:
  run:
    dir: ${out_root}/${sweep}/${method.name}/seed=${seed}
  sweep:
    dir: ${out_root}/${sweep}
    subdir: ${method.name}/seed=${seed}
  job:
    chdir: false
  # each command's Hydra record (config, overrides) in a folder of its own, so that a resume keeps the history and
  # a command refused because another holds the run folder (crilx.runlock) overwrites nothing of the holder's
  output_subdir: .hydra/${now:%Y%m%d-%H%M%S-%f}
