# CRIL: generated first frames rolled out by the previous policy and next-frame predictor.
defaults:
  - /schema/replay/cril@_here_   # the option's typed schema (crilx.config.GROUP_SCHEMAS)
  - _self_

name: cril
length_margin: 1.0      # rollout cap = margin x the task's longest demonstration
imagine_end: ${budget.imagine_end}   # where an imagined trajectory ends (crilx.replay.cril.IMAGINATION_ENDS)
episode_factor: 1       # imagined trajectories per earlier task = factor x the new task's demonstrations (1: parity)
soft_labels: ${budget.soft_labels}      # imagined frames labelled with the previous policy's distribution over moves, not its argmax
leg_cap: ${budget.imagine_leg_cap}   # no imagined leg longer than the task's longest real one of that move
labeller: previous      # who imagines and labels an earlier task: previous (the paper's: the policy after the last
                        # stage) or learned (the policy as it was when that task was learned; a copy a task kept)
predictor_data: mixed   # what the predictor learns from after a stage (crilx.replay.cril.PREDICTOR_DATA): mixed (the
                        # paper's: real demonstrations and the imagined replay), real (the new task's real transitions
                        # only: reach's scene kept and its motion lost, cril 0.83 -> 0.69 over three seeds,
                        # experiments/quick_first_frames/cril_predictor_real/) or early (the real ones and the first
                        # predictor_depth frames of each imagined trajectory: 0.80 -> 0.73 over five seeds,
                        # experiments/quick_first_frames/cril_predictor_early/)
predictor_depth: 20
predictor_weights: ${budget.predictor_weights}   # whose next frames an earlier task is imagined with
                        # (crilx.replay.cril.PREDICTOR_WEIGHTS): previous (the paper's: the predictor after the last
                        # stage) or learned (the predictor as it was at the end of that task's own stage; a copy of its
                        # weights kept a task): cril 0.800 -> 0.878 over five seeds, the quick preset's
                        # (experiments/quick_first_frames/cril_predictor_learned/)
