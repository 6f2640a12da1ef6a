"""The bias video a whole-demonstration MoCoGAN starts from (`crilx.models.mocogan_nets.TaskBiasVideo`), drawn from
the quick preset's training demonstrations: per task, the mean of all 20 episodes at each of 16 evenly spaced
phases (first row), then the means of four groups of five along the first principal component of their phase
frames (the next four rows), as `generator.task_bias_modes` 1 and 4 seed it.

    python experiments/replay/probes/phase_means.py OUT.png
"""
import sys

import numpy as np
import torch
from PIL import Image

from crilx.config import compose_config
from crilx.data.store import DemoStore
from crilx.models.dcgan import principal_group_means
from crilx.sources import spec_for_task

PHASES, TASKS = 16, ["reach-v3", "button-press-v3"]

cfg = compose_config(["preset=quick"])
rows = []
for task in TASKS:
    tr = DemoStore(cfg.data.root).load(spec_for_task(task, cfg))
    eps = np.stack([tr.frames[s + np.round(np.linspace(0, n - 1, PHASES)).astype(int)]
                    for s, n in zip(tr.episode_starts[:20], tr.lengths[:20], strict=True)]).astype(np.float32)
    videos = [eps.mean(0), *principal_group_means(torch.from_numpy(eps), 4).numpy()]
    rows += [np.concatenate(list(v), 1) for v in videos]
Image.fromarray(np.concatenate(rows, 0).clip(0, 255).astype(np.uint8)).save(sys.argv[1])
