# CRIL: generated first frames rolled out by the previous policy and next-frame predictor.
name: cril
length_margin: 1.0      # rollout cap = margin x the task's longest demonstration
