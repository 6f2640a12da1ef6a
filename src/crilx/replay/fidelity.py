"""Replay fidelity: how close what a strategy replays for an earlier task is to that task's real data.

Computed per stage and earlier task from what the protocol allows: held-out real frames (read for diagnostics,
recorded in the ledger, never trained on) and a few numbers kept when the task was learned (its action
histogram and demonstration lengths). Five figures, each cheap:

- `kid`: kernel inception distance between replayed and held-out real frames, over the features of a fixed,
  randomly initialised convolutional network that the framework seeds itself (no downloaded weights; random
  conv features separate image distributions well enough to rank replay, though not to compare with
  published FIDs). Unbiased MMD^2 with the cubic polynomial kernel, so 0 means the same distribution.
- `identifiability`: share of replayed frames that a nearest-class-mean classifier, fitted on held-out real
  frames of every learned task and of the task about to be learned, in that feature space, assigns to the
  task they were generated for, and that lie within that task's reach (no farther from its mean than
  `REACH` times its farthest real frame: noise is nobody's). Features are standardised by their spread
  within a task (around its own mean), floored at the median feature's: the spread over all tasks is
  mostly the difference between tasks, which inflated every reach until noise fell inside one, and a
  task's first frames share one scene, so without the floor the features that barely vary over a few
  real frames put every generated frame thousands of reaches away. None with a single class.
- `variety`: how much the replayed first frames of a task differ from one another, as a share of how much
  its held-out real first frames do (mean pairwise pixel distance, replayed over real): 1 for replay as varied
  as the task, 0 for one frame drawn again and again, above 1 for noise. The other figures miss a generator
  that draws every episode's mean scene: its KID is small and its frames are identified, yet a replayed
  episode then starts where no real one did, with the object or goal at its average place. A replay of single
  states (DGR's) is set against real frames of every kind instead.
- `action_tv`: total-variation distance between the replayed and the real action histogram of the task;
  `stop_rate`: share of replayed episodes that end with the stop action (every real demonstration does);
  `length_mean` beside `real_length_mean`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from crilx.frames import uint8_to_float
from crilx.sim.actions import NUM_ACTIONS, STOP
from crilx.trajectories import Trajectories

FEATURE_SEED = 20181  # fixed: every run, method and stage measures in the same feature space
# a task's reach, in multiples of its farthest real frame from its mean. On the quick preset's first frames,
# uniform noise lies 19-77 of them away and the paper's WGAN-GP after 200 critic steps 15-83; with a task
# bias, button and drawer samples lie 1.4-1.9 away and reach samples (scene right, goal dot faint) 5-7
REACH = 3.0


@dataclass(frozen=True)
class TaskProfile:
    """What is kept of a task's real data when it is learned: a few numbers, not the data."""

    actions: tuple[int, ...]  # action histogram of its training demonstrations
    length_mean: float
    length_std: float
    length_min: int = 0
    length_max: int = 0
    episodes: int = 0

    @staticmethod
    def of(real: Trajectories) -> TaskProfile:
        lengths = real.lengths.astype(float)
        hist = np.bincount(real.actions, minlength=NUM_ACTIONS)
        return TaskProfile(tuple(int(v) for v in hist), float(lengths.mean()), float(lengths.std()),
                           int(lengths.min()), int(lengths.max()), int(real.num_episodes))


def feature_net(seed: int = FEATURE_SEED) -> nn.Module:
    """A fixed random conv net, 64x64 RGB -> 256 features (global average and max pooled)."""
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(seed)
        net = nn.Sequential(
            nn.Conv2d(3, 32, 5, stride=2, padding=2), nn.ReLU(),
            nn.Conv2d(32, 64, 3, stride=2, padding=1), nn.ReLU(),
            nn.Conv2d(64, 128, 3, stride=2, padding=1), nn.ReLU(),
        )  # fmt: skip
    return net.eval().requires_grad_(False)


_NET: dict[int, nn.Module] = {}


@torch.inference_mode()
def features(frames: np.ndarray, batch: int = 256) -> np.ndarray:
    """(N, 64, 64, 3) uint8 -> (N, 256) float64 features in the fixed space."""
    net = _NET.setdefault(FEATURE_SEED, feature_net())
    out = []
    for s in range(0, len(frames), batch):
        x = uint8_to_float(torch.from_numpy(np.ascontiguousarray(frames[s : s + batch])))
        h = net(x)
        out.append(torch.cat([h.mean((2, 3)), h.amax((2, 3))], 1).double().numpy())
    return np.concatenate(out) if out else np.zeros((0, 256))


def kid(a: np.ndarray, b: np.ndarray) -> float | None:
    """Unbiased MMD^2 with k(x, y) = (x.y / d + 1)^3 between two feature sets; None with fewer than 2 each."""
    if len(a) < 2 or len(b) < 2:
        return None
    d = a.shape[1]
    kxx, kyy, kxy = ((a @ a.T) / d + 1) ** 3, ((b @ b.T) / d + 1) ** 3, ((a @ b.T) / d + 1) ** 3
    m, n = len(a), len(b)
    xx = (kxx.sum() - np.trace(kxx)) / (m * (m - 1))
    yy = (kyy.sum() - np.trace(kyy)) / (n * (n - 1))
    return float(xx + yy - 2 * kxy.mean())


def identifiability(replayed: np.ndarray, task: int, real_by_task: Mapping[int, np.ndarray]) -> float | None:
    """Share of replayed features nearest (standardised) to the real mean of `task` among all learned tasks."""
    if not len(replayed) or task not in real_by_task or len(real_by_task) < 2:
        return None  # with one class every frame is "identified": no figure
    pool = np.concatenate(list(real_by_task.values()))
    spread = np.concatenate([r - r.mean(0) for r in real_by_task.values()]).std(0)  # within tasks
    mu, sd = pool.mean(0), np.sqrt(spread**2 + np.median(spread) ** 2) + 1e-9
    names = sorted(real_by_task)
    means = np.stack([((real_by_task[t] - mu) / sd).mean(0) for t in names])
    # a class's reach: REACH x the farthest of its own real frames from its mean; beyond it a frame is nobody's
    radius = {t: REACH * float(np.sqrt((((real_by_task[t] - mu) / sd - means[k]) ** 2).sum(-1)).max())
              for k, t in enumerate(names)}
    z = (replayed - mu) / sd
    dist = np.sqrt(((z[:, None, :] - means[None]) ** 2).sum(-1))
    nearest = dist.argmin(1)
    ok = (np.asarray(names)[nearest] == task) & (dist[:, names.index(task)] <= radius[task])
    return float(np.mean(ok))


def _mean_pairwise_distance(frames: np.ndarray) -> float:
    """Row by row, not through a Gram matrix, whose rounding leaves identical frames apart by ~1e-4."""
    x = frames.reshape(len(frames), -1).astype(np.float64) / 255.0
    d = [np.sqrt(((x[i] - x[i + 1 :]) ** 2).sum(1)) for i in range(len(x) - 1)]
    return float(np.concatenate(d).mean())


def variety(replayed_firsts: np.ndarray, real_firsts: np.ndarray) -> float | None:
    """Mean pairwise pixel distance of replayed first frames over that of real ones; None with fewer than 2
    of either, or real first frames all alike."""
    if len(replayed_firsts) < 2 or len(real_firsts) < 2:
        return None
    real = _mean_pairwise_distance(real_firsts)
    return None if real == 0 else _mean_pairwise_distance(replayed_firsts) / real


def _variety(part: Trajectories, real: Trajectories | None, rng: np.random.Generator, most: int = 64) -> float | None:
    """`variety` of a task's replay: its first frames against the real first frames, or, where the replay is
    single states (every episode one frame long, as DGR's), its states against real frames of every kind.
    Its own random stream, so the other figures' subsamples are those they always were."""
    if real is None or not part.num_episodes:
        return None

    def some(frames: np.ndarray) -> np.ndarray:
        return frames if len(frames) <= most else frames[np.sort(rng.choice(len(frames), most, replace=False))]

    if int(part.lengths.max()) == 1:
        return variety(some(part.frames), some(real.frames))
    return variety(some(part.first_frames()), real.first_frames())


def action_tv(replayed: Sequence[int], real: Sequence[int]) -> float | None:
    """Total-variation distance between two action histograms (counts); None if either is empty."""
    p, q = np.asarray(replayed, float), np.asarray(real, float)
    if p.sum() == 0 or q.sum() == 0:
        return None
    return float(0.5 * np.abs(p / p.sum() - q / q.sum()).sum())


def measure(replay: Trajectories, heldout: Mapping[int, Trajectories],
            profiles: Mapping[int, TaskProfile], max_frames: int = 512, seed: int = 0) -> dict[str, dict]:
    """Per earlier task in `replay`: kid, identifiability, variety, action_tv, stop_rate and lengths (JSON-ready)."""
    rng = np.random.default_rng(seed)

    variety_rng = np.random.default_rng([seed, 1])

    def subsample(frames: np.ndarray) -> np.ndarray:
        if len(frames) <= max_frames:
            return frames
        return frames[np.sort(rng.choice(len(frames), max_frames, replace=False))]

    real_feats = {t: features(subsample(h.frames)) for t, h in heldout.items()}
    out: dict[str, dict] = {}
    for task in (int(t) for t in np.unique(replay.task)):
        part = replay.of_task(task)
        feats = features(subsample(part.frames))
        prof = profiles.get(task)
        last = part.actions[part.episode_ends - 1]
        out[str(task)] = {
            "kid": kid(feats, real_feats[task]) if task in real_feats else None,
            "identifiability": identifiability(feats, task, real_feats),
            "variety": _variety(part, heldout.get(task), variety_rng),
            "action_tv": None if prof is None else action_tv(np.bincount(part.actions, minlength=NUM_ACTIONS),
                                                              prof.actions),
            "stop_rate": float(np.mean(last == STOP)) if part.num_episodes else None,
            "length_mean": float(part.lengths.mean()) if part.num_episodes else None,
            "real_length_mean": None if prof is None else prof.length_mean,
            "episodes": int(part.num_episodes),
            "frames": int(part.num_frames),
        }
    return out
