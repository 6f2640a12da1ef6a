"""cril with a perfect first-frame generator: the task's own training first frames, kept when it is learned.

An ablation, not a method (it keeps real frames, which generative replay must not): it splits cril's gap to
rehearsal into what the first-frame generator costs (cril against this) and what the predictor's imagined frames
and the previous policy's labels cost (this against rehearsal). Everything else is the quick run's: the same
predictor, imagination, budgets and evaluation. Run like `crilx`, with the generator's name set here:

    python experiments/replay/probes/stored_first.py +method=cril seed=0 preset=quick threads=1 eval.workers=1 \
        progress=false out_root=/work/runs_stored

The wgangp config node stays in place for its keys; its hyperparameters are ignored, and the run's `spent`
shows 0 generator updates. Use Hydra's basic launcher (seeds one after another; several processes for several at
a time): the generator is registered in this file, which joblib's worker processes do not import.
"""
import sys

import numpy as np

from crilx.models.registry import FRAME_GENERATORS

NAME = "stored_first_frames"


@FRAME_GENERATORS.register(NAME)
class StoredFirstFrames:
    """Keeps, per task, the first frames of the first fit that holds it: the task's real training first frames
    (later fits see those same frames back as replay, and keep them as they are)."""

    def __init__(self, num_tasks: int, device, seed: int, **_ignored) -> None:
        self.store: dict[int, np.ndarray] = {}
        self.rng = np.random.default_rng(seed)

    def fit(self, frames, task_ids, steps, batch_size, progress=False, log=None) -> dict:
        for t in np.unique(task_ids):
            self.store.setdefault(int(t), np.asarray(frames[task_ids == t]).copy())
        return {"updates": 0, "samples": 0, "seconds": 0.0}

    def sample(self, n: int, task_id: int) -> np.ndarray:
        kept = self.store[int(task_id)]
        return kept[self.rng.choice(len(kept), n, replace=n > len(kept))]

    def state_dict(self) -> dict:
        return {"store": {k: v.copy() for k, v in self.store.items()}, "rng": self.rng.bit_generator.state}

    def load_state_dict(self, state: dict) -> None:
        self.store = {int(k): np.asarray(v) for k, v in state["store"].items()}
        self.rng.bit_generator.state = state["rng"]

    def memory_bytes(self) -> int:
        return int(sum(v.nbytes for v in self.store.values()))


if __name__ == "__main__":
    from crilx.cli.train import main

    sys.argv = [sys.argv[0], f"generator.name={NAME}", *sys.argv[1:]]  # before any -m, which must come last
    main()
