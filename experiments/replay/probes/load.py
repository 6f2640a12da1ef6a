"""First frames of the quick preset, read through the demonstration store ($CRILX_DATA): 20 training and 5 held-out a
task, from the same spec (expert version, env settings, seed) a quick run would load."""
import numpy as np

from crilx.config import compose_config
from crilx.data.store import DemoStore
from crilx.sources import spec_for_task

TASKS = ["reach-v3", "button-press-v3", "drawer-open-v3"]


def firsts(task, cfg=None):
    cfg = cfg if cfg is not None else compose_config(["preset=quick"])
    return np.asarray(DemoStore(cfg.data.root).load(spec_for_task(task, cfg)).first_frames())


def quick():
    cfg = compose_config(["preset=quick"])
    fr = [firsts(t, cfg) for t in TASKS]
    train = np.concatenate([f[:20] for f in fr])
    tt = np.repeat(np.arange(3), 20)
    held = {i: f[20:] for i, f in enumerate(fr)}
    return train, tt, held
