"""Rehearsal whose stored demonstrations carry the previous policy's labels, as cril labels its imagined frames.

An ablation, not a method: the frames are the real ones rehearsal keeps, and every frame's action is what the
policy after the previous stage would do there (its likeliest move; stop on each episode's last frame, as cril's
`imagine` labels the frame an imagined trajectory ends on). With `stored_first.py` it splits cril's gap to
rehearsal into its parts: rehearsal -> this (the labels) -> stored first frames (the predictor's imagined frames)
-> cril (the first-frame generator). Run like `crilx`:

    python experiments/replay/probes/relabelled_rehearsal.py +method=rehearsal seed=0 preset=quick threads=1 \
        eval.workers=1 progress=false out_root=/work/runs_relabelled
"""
import sys

import numpy as np
import torch

from crilx.frames import to_tensor
from crilx.replay.base import REPLAYS
from crilx.replay.rehearsal import Rehearsal
from crilx.sim.actions import STOP
from crilx.trajectories import Trajectories

NAME = "rehearsal_relabelled"


@torch.inference_mode()
def cril_labels(policy: torch.nn.Module, buffer: Trajectories, device, batch: int = 512) -> np.ndarray:
    """Every frame's likeliest move under `policy` (stop excluded), STOP on each episode's last frame."""
    was = policy.training
    policy.eval()
    out = []
    for s in range(0, buffer.num_frames, batch):
        p = policy(to_tensor(buffer.frames[s : s + batch], device))
        p[:, STOP] = -torch.inf
        out.append(p.argmax(1).cpu())
    policy.train(was)
    labels = torch.cat(out).numpy().astype(np.int64)
    labels[buffer.episode_ends - 1] = STOP
    return labels


@REPLAYS.register(NAME)
class RelabelledRehearsal(Rehearsal):
    def __init__(self, cfg, num_tasks: int, device: torch.device, seed: int) -> None:
        super().__init__(cfg, num_tasks, device, seed)
        self.device = device

    def before_task(self, ctx) -> Trajectories:
        b = self.buffer
        if not b.num_episodes:
            return b
        labels = cril_labels(ctx.policy, b, self.device)
        agree = float((labels == b.actions).mean())
        ctx.log({"event": "relabelled", "agreement_with_expert": agree})
        print(f"relabelled {b.num_frames} stored frames; agreement with the expert's labels {agree:.3f}", flush=True)
        return Trajectories(b.frames, labels, b.episode_ends, b.task, moves=b.moves)


if __name__ == "__main__":
    from crilx.cli.train import main

    sys.argv = [sys.argv[0], *sys.argv[1:], f"replay.name={NAME}"]
    main()
