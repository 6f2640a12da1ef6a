# Weights & Biases; offline unless you set logger.mode=online. metrics.jsonl is written in every case.
name: wandb
project: crilx
entity: null
mode: offline
dir: null               # defaults to the run dir
