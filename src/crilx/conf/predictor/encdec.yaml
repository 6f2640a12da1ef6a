# The paper's action- and task-conditioned encoder-decoder next-frame predictor (MSE loss).
name: encdec
steps: ${budget.predictor_steps}
batch_size: ${budget.predictor_batch}
base_channels: ${budget.predictor_width}
code_dim: 64
embed_dim: 64
residual: true
lr: 2.0e-4
