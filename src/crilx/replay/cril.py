"""cril: first frames from a task-conditional generator, rolled out by the previous policy and predictor.

p(tau) = rho0(s0) * prod_i pi(a_i | s_i) * p(s_{i+1} | s_i, a_i): the generator
only has to model first frames; the policy picks each action and the predictor
imagines the next frame, until the policy says stop or the task's length cap.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from crilx.frames import float_to_uint8, to_tensor
from crilx.models.registry import FRAME_GENERATOR, PREDICTOR
from crilx.replay.base import REPLAYS, StageContext
from crilx.replay.diagnostics import save_json, save_replay_diagnostics
from crilx.replay.generative import build_part
from crilx.sim.actions import NUM_ACTIONS, STOP
from crilx.trajectories import Trajectories


@torch.inference_mode()
def imagine(
    first: np.ndarray, task: int, policy: torch.nn.Module, predictor: Any, cap: int, device: torch.device
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Roll out every first frame at once; each trajectory ends with STOP or after `cap` frames.

    first: (n, 64, 64, 3) uint8 -> n pairs (frames (T, 64, 64, 3) uint8, actions (T,) int64).
    """
    was = policy.training
    policy.eval()
    n = len(first)
    x = to_tensor(first, device)
    tasks = torch.full((n,), task, dtype=torch.long, device=device)
    frames = torch.zeros((cap, n, 64, 64, 3), dtype=torch.uint8, device=device)
    actions = torch.zeros((cap, n), dtype=torch.long, device=device)
    length = torch.full((n,), cap, dtype=torch.long, device=device)
    alive = torch.ones(n, dtype=torch.bool, device=device)
    for t in range(cap):
        a = policy(x).argmax(1)
        frames[t] = float_to_uint8(x)
        actions[t] = a
        stopped = alive & (a == STOP)
        length[stopped] = t + 1
        alive &= ~stopped
        if not alive.any() or t == cap - 1:
            break
        x = predictor.step(x, a, tasks)
    policy.train(was)
    f, a, ln = frames.cpu().numpy(), actions.cpu().numpy(), length.cpu().numpy()
    return [(f[: ln[i], i], a[: ln[i], i]) for i in range(n)]


@REPLAYS.register("cril")
class CRIL:
    needs = (FRAME_GENERATOR, PREDICTOR)
    keeps_real_data = False
    offline = False

    def __init__(self, cfg, num_tasks: int, device: torch.device, seed: int, length_margin: float) -> None:
        self.device = device
        self.generator, self.gen_budget = build_part(cfg, FRAME_GENERATOR, num_tasks, device, seed)
        self.predictor, self.pred_budget = build_part(cfg, PREDICTOR, num_tasks, device, seed + 7,
                                                      num_actions=NUM_ACTIONS)
        self.length_margin = float(length_margin)
        self.caps: dict[int, int] = {}  # per learned task: the longest demonstration, the rollout cap

    def before_task(self, ctx: StageContext) -> Trajectories:
        parts = []
        for task in sorted(self.caps):
            first = self.generator.sample(ctx.new_episodes, task)
            cap = max(2, int(round(self.caps[task] * self.length_margin)))
            episodes = imagine(first, task, ctx.policy, self.predictor, cap, self.device)
            parts.append(Trajectories.from_episodes(episodes, task, replayed=True))
        replay = Trajectories.concat(parts)
        save_replay_diagnostics(ctx.diag_dir, replay, ctx.task_names)
        return replay

    def after_task(self, ctx: StageContext, real: Trajectories, replay: Trajectories) -> dict[str, dict]:
        for task in ctx.tasks:
            self.caps[task] = int(real.of_task(task).lengths.max())
        if ctx.last:
            return {}  # nothing is replayed after the last task; training now would only cost time
        mixed = Trajectories.concat([real, replay])
        g = self.generator.fit(mixed.first_frames(), mixed.task, self.gen_budget.steps, self.gen_budget.batch_size,
                               progress=ctx.progress, log=ctx.log)
        src, dst, actions = mixed.transitions()
        tasks = mixed.frame_task()[src]
        chained = np.r_[src[1:] == dst[:-1], False]
        p = self.predictor.fit(mixed.frames[src], actions, mixed.frames[dst], tasks, self.pred_budget.steps,
                               self.pred_budget.batch_size, progress=ctx.progress, log=ctx.log, chained=chained)
        if ctx.heldout is not None:
            errors = {ctx.task_names[t]: self.predictor.open_loop_error(ctx.heldout(t)) for t in ctx.tasks}
            save_json(ctx.diag_dir, "predictor_open_loop.json", errors)
            for name, e in errors.items():
                ctx.log({"event": "predictor_open_loop", "task": name, **_flat(e)})
        return {"generator": self.gen_budget.spent(g), "predictor": self.pred_budget.spent(p)}

    def state_dict(self) -> dict[str, Any]:
        return {"generator": self.generator.state_dict(), "predictor": self.predictor.state_dict(),
                "caps": dict(self.caps)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.generator.load_state_dict(state["generator"])
        self.predictor.load_state_dict(state["predictor"])
        self.caps = {int(k): int(v) for k, v in state["caps"].items()}

    def memory_bytes(self) -> int:
        return int(self.generator.memory_bytes() + self.predictor.memory_bytes())


def _flat(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}_"))
        elif isinstance(v, (int, float)):
            out[f"{prefix}{k}"] = v
    return out
