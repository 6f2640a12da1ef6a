"""First frames of the quick preset from the demonstration store ($CRILX_DATA): 20 training and 5 held-out a task."""
import json, os, numpy as np, glob
def firsts(task, n_eps=25):
    for k in glob.glob(os.path.join(os.environ.get("CRILX_DATA", "data"), task, "*/")):
        m = json.load(open(k + "manifest.json"))
        if m["spec"]["episodes"] == n_eps:
            f = np.load(k + "frames.npy", mmap_mode="r"); e = np.load(k + "episode_ends.npy")
            starts = np.r_[0, e[:-1]]
            return np.asarray(f[starts])
TASKS = ["reach-v3", "button-press-v3", "drawer-open-v3"]
def quick():
    fr = [firsts(t) for t in TASKS]
    train = np.concatenate([f[:20] for f in fr]); tt = np.repeat(np.arange(3), 20)
    held = {i: f[20:] for i, f in enumerate(fr)}
    return train, tt, held
