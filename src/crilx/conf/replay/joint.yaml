# The offline model: one training stage on all tasks' data at once (alpha_ideal of the Omega metrics).
name: joint
