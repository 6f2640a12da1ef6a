"""Closed-loop success: roll the policy out in the simulator on evaluation resets seeded apart from the demos."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from crilx.data.seeds import episode_seed
from crilx.frames import uint8_to_float
from crilx.sim.actions import STOP
from crilx.sim.rollout import Episode, rollout


@dataclass(frozen=True)
class RolloutJob:
    task: str
    seeds: tuple[int, ...]
    cap: int
    stop_threshold: float | None = None  # see closed_loop_action


def closed_loop_action(logits: torch.Tensor, stop_threshold: float | None) -> int:
    """The move a policy makes in the simulator: its most likely action, except that it stops only when
    p(stop) >= `stop_threshold` (None: plain argmax) and otherwise makes its most likely move.

    Meta-World ends an episode the moment it reports success, so a stop can never add a success; it can only end
    an episode early. A demonstration holds one stop, on the success frame, which looks almost like the frames
    before it, so an argmax policy stops a move or two short. The threshold asks for a confident stop; it does
    not change which episodes Meta-World counts as successes.
    """
    if stop_threshold is None:
        return int(logits.argmax(-1).item())
    p = logits.softmax(-1).reshape(-1)
    if float(p[STOP]) >= stop_threshold:
        return STOP
    moves = p.clone()
    moves[STOP] = -1.0
    return int(moves.argmax().item())


def eval_seeds(base: int, task: str, episodes: int) -> tuple[int, ...]:
    return tuple(episode_seed(base, task, "eval", k) for k in range(episodes))


def policy_actor(policy: torch.nn.Module, device: torch.device,
                 stop_threshold: float | None = None) -> Callable[[Any, np.ndarray], int]:
    policy.eval()

    @torch.inference_mode()
    def act(env: Any, frame: np.ndarray) -> int:
        x = uint8_to_float(torch.from_numpy(np.ascontiguousarray(frame))[None].to(device))
        return closed_loop_action(policy(x)[0], stop_threshold)

    return act


def run_policy(env: Any, policy: torch.nn.Module, device: torch.device, job: RolloutJob) -> list[Episode]:
    act = policy_actor(policy, device, job.stop_threshold)
    return [rollout(env, act, s, job.cap) for s in job.seeds]


def run_expert_job(env: Any, expert: Any, job: RolloutJob) -> list[Episode]:
    return [rollout(env, expert.act, s, job.cap, on_reset=expert.reset) for s in job.seeds]


def save_gif(path: Path, frames: np.ndarray, scale: int = 3, fps: int = 8) -> Path:
    """Upscaled animation of an episode, written atomically."""
    import io

    import imageio.v2 as imageio

    from crilx.io import atomic_write_bytes

    big = np.repeat(np.repeat(np.asarray(frames), scale, axis=1), scale, axis=2)
    buf = io.BytesIO()
    imageio.mimsave(buf, list(big), format="GIF", duration=1000 / fps, loop=0)
    return atomic_write_bytes(path, buf.getvalue())


@dataclass(frozen=True)
class WorkerSpec:
    """What a rollout worker needs to rebuild the policy and the env in its own process (all picklable)."""

    policy_name: str
    policy_kwargs: dict
    source: str
    cfg: dict  # the run's resolved config as plain containers (the env settings live in it)


_WORKER: dict[str, Any] = {}


def _worker_init(spec: WorkerSpec) -> None:
    from omegaconf import OmegaConf

    from crilx.models.policy import POLICIES
    from crilx.sources import SOURCES

    torch.set_num_threads(1)
    _WORKER["policy"] = POLICIES.build(spec.policy_name, **spec.policy_kwargs)
    _WORKER["source"] = SOURCES.build(spec.source)
    _WORKER["cfg"] = OmegaConf.create(spec.cfg)
    _WORKER["envs"] = {}


def _worker_rollouts(job: RolloutJob, state: dict) -> list[Episode]:
    envs = _WORKER["envs"]
    if job.task not in envs:
        envs[job.task] = _WORKER["source"].make_env(_WORKER["cfg"], job.task)
    policy = _WORKER["policy"]
    policy.load_state_dict(state)
    return run_policy(envs[job.task], policy, torch.device("cpu"), job)


class RolloutPool:
    """Worker processes kept for the whole run, so their start-up (imports, env builds) is paid once."""

    def __init__(self, spec: WorkerSpec, workers: int) -> None:
        from concurrent.futures import ProcessPoolExecutor

        from crilx.parallel import spawn_context

        self.pool = ProcessPoolExecutor(workers, mp_context=spawn_context(), initializer=_worker_init,
                                        initargs=(spec,))
        self.workers = workers

    def run(self, jobs: list[RolloutJob], policy: torch.nn.Module) -> list[list[Episode]]:
        """Split each job's seeds over the workers; returns episodes per job in seed order."""
        state = {k: v.detach().cpu() for k, v in policy.state_dict().items()}
        futures = []
        for job in jobs:
            chunks = [job.seeds[i :: self.workers] for i in range(self.workers)]
            futures.append([self.pool.submit(_worker_rollouts, RolloutJob(job.task, c, job.cap, job.stop_threshold),
                                             state)
                            for c in chunks if c])
        out = []
        for job, fs in zip(jobs, futures):
            by_seed = {e.seed: e for f in fs for e in f.result()}
            out.append([by_seed[s] for s in job.seeds])
        return out

    def close(self) -> None:
        self.pool.shutdown(cancel_futures=True)
