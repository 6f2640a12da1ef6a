"""The one container every part exchanges: episodes of frames and discrete actions joined along time."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FRAME_SHAPE = (64, 64, 3)


@dataclass(frozen=True)
class Trajectories:
    """Episodes stored end to end.

    frames:       (N, 64, 64, 3) uint8, every frame of every episode
    actions:      (N,) int64, the action taken at each frame (0 = stop ends an episode)
    episode_ends: (E,) int64, cumulative end index of each episode (exclusive)
    task:         (E,) int64, task index of each episode
    replayed:     True when the data was generated, not recorded
    moves:        (N,) int64, the move executed at each frame where it may differ from the action (labels
                  collected under DART noise), else None: the actions were executed
    targets:      (N, A) float32, the label of each frame as a distribution over the A actions where a policy gave
                  it (replay with soft labels; its argmax is `actions`), else None: the one-hot of `actions`
    """

    frames: np.ndarray
    actions: np.ndarray
    episode_ends: np.ndarray
    task: np.ndarray
    replayed: bool = False
    moves: np.ndarray | None = None
    targets: np.ndarray | None = None

    def __post_init__(self) -> None:
        n = len(self.frames)
        if self.frames.dtype != np.uint8 or self.frames.shape[1:] != FRAME_SHAPE:
            raise ValueError(f"frames must be uint8 (N, 64, 64, 3), got {self.frames.dtype} {self.frames.shape}")
        if self.actions.shape != (n,):
            raise ValueError(f"actions must have shape ({n},), got {self.actions.shape}")
        if self.moves is not None and self.moves.shape != (n,):
            raise ValueError(f"moves must have shape ({n},), got {self.moves.shape}")
        if self.targets is not None and (self.targets.ndim != 2 or len(self.targets) != n):
            raise ValueError(f"targets must have shape ({n}, actions), got {self.targets.shape}")
        if self.episode_ends.shape != self.task.shape:
            raise ValueError("episode_ends and task must have one entry per episode")
        if len(self.episode_ends) and (
            self.episode_ends[-1] != n or np.any(np.diff(self.episode_ends) <= 0) or self.episode_ends[0] <= 0
        ):
            raise ValueError("episode_ends must be strictly increasing, positive and end at len(frames)")
        if not len(self.episode_ends) and n:
            raise ValueError("frames given without episode_ends")

    # -- construction -------------------------------------------------------
    @staticmethod
    def empty() -> Trajectories:
        return Trajectories(
            np.zeros((0, *FRAME_SHAPE), np.uint8), np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64)
        )

    @staticmethod
    def from_episodes(
        episodes: list[tuple[np.ndarray, ...]], task: int | list[int], replayed: bool = False
    ) -> Trajectories:
        """Join (frames (T, 64, 64, 3), actions (T,)) pairs, or (frames, actions, targets (T, A) or None) triples
        (None: hard labels, as a pair); `task` is one id for all or one per episode."""
        if not episodes:
            return Trajectories.empty()
        tasks = [task] * len(episodes) if isinstance(task, (int, np.integer)) else list(task)
        frames = np.concatenate([np.asarray(e[0], np.uint8) for e in episodes])
        actions = np.concatenate([np.asarray(e[1], np.int64) for e in episodes])
        ends = np.cumsum([len(e[1]) for e in episodes]).astype(np.int64)
        kinds = {len(e) == 3 and e[2] is not None for e in episodes}
        if len(kinds) > 1:
            raise ValueError("episodes with and without soft labels cannot be joined: give every one targets or none")
        targets = np.concatenate([np.asarray(e[2], np.float32) for e in episodes]) if kinds.pop() else None
        return Trajectories(frames, actions, ends, np.asarray(tasks, np.int64), replayed, targets=targets)

    @staticmethod
    def concat(parts: list[Trajectories]) -> Trajectories:
        parts = [p for p in parts if p.num_episodes]
        if not parts:
            return Trajectories.empty()
        offsets = np.cumsum([0] + [p.num_frames for p in parts[:-1]])
        moved = any(p.moves is not None for p in parts)
        widths = {p.targets.shape[1] for p in parts if p.targets is not None}
        if len(widths) > 1:
            raise ValueError(f"soft labels over different numbers of actions: {sorted(widths)}")
        width = widths.pop() if widths else None
        return Trajectories(
            np.concatenate([p.frames for p in parts]),
            np.concatenate([p.actions for p in parts]),
            np.concatenate([p.episode_ends + o for p, o in zip(parts, offsets)]),
            np.concatenate([p.task for p in parts]),
            replayed=all(p.replayed for p in parts),
            moves=np.concatenate([p.executed for p in parts]) if moved else None,
            targets=None if width is None else np.concatenate([p.soft_targets(width) for p in parts]),
        )

    # -- views --------------------------------------------------------------
    @property
    def num_frames(self) -> int:
        return int(len(self.frames))

    @property
    def num_episodes(self) -> int:
        return int(len(self.episode_ends))

    @property
    def episode_starts(self) -> np.ndarray:
        return np.concatenate([[0], self.episode_ends[:-1]]).astype(np.int64)

    @property
    def executed(self) -> np.ndarray:
        """(N,) the move executed at each frame: what a transition model must learn from."""
        return self.actions if self.moves is None else self.moves

    def soft_targets(self, num_actions: int) -> np.ndarray:
        """(N, num_actions) float32: the soft labels where there are any, else the one-hot of the actions."""
        if self.targets is not None:
            return self.targets
        return np.eye(num_actions, dtype=np.float32)[self.actions]

    def with_task(self, task: int) -> Trajectories:
        """The same episodes, every one of them labelled task `task`."""
        return Trajectories(self.frames, self.actions, self.episode_ends, np.full(self.num_episodes, task, np.int64),
                            self.replayed, self.moves, self.targets)

    @property
    def lengths(self) -> np.ndarray:
        return np.diff(np.concatenate([[0], self.episode_ends])).astype(np.int64)

    def frame_task(self) -> np.ndarray:
        """(N,) task id of every frame."""
        return np.repeat(self.task, self.lengths)

    def episode(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        s, e = int(self.episode_starts[i]), int(self.episode_ends[i])
        return self.frames[s:e], self.actions[s:e]

    def select(self, episode_ids: np.ndarray | list[int]) -> Trajectories:
        """A copy holding only the given episodes, in the given order."""
        ids = np.asarray(episode_ids, np.int64)
        if not len(ids):
            return Trajectories.empty()
        return self._spans(self.episode_starts[ids], self.episode_ends[ids], self.task[ids])

    def head(self, k: int) -> Trajectories:
        """A copy holding each episode's first `k` frames (all of a shorter one)."""
        if k < 1:
            raise ValueError(f"head needs k >= 1 frames an episode, got {k}")
        if not self.num_episodes:
            return Trajectories.empty()
        starts = self.episode_starts
        return self._spans(starts, np.minimum(self.episode_ends, starts + k), self.task.copy())

    def _spans(self, starts: np.ndarray, ends: np.ndarray, task: np.ndarray) -> Trajectories:
        """A copy holding frames [starts[i], ends[i]) as episode i of task task[i], with their labels."""
        index = np.concatenate([np.arange(s, e) for s, e in zip(starts, ends)])
        return Trajectories(
            np.ascontiguousarray(self.frames[index]),
            self.actions[index],
            np.cumsum(ends - starts).astype(np.int64),
            task,
            self.replayed,
            None if self.moves is None else self.moves[index],
            None if self.targets is None else self.targets[index],
        )

    def of_task(self, task: int) -> Trajectories:
        return self.select(np.flatnonzero(self.task == task))

    def first_frames(self) -> np.ndarray:
        """(E, 64, 64, 3) the first frame of each episode."""
        return self.frames[self.episode_starts]

    def transitions(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Indices (i, i+1) of consecutive frames inside episodes, and the move executed between them.

        Returns (src index (M,), dst index (M,), move (M,)); the last frame of an episode has no successor.
        """
        last = np.zeros(self.num_frames, bool)
        last[self.episode_ends - 1] = True
        src = np.flatnonzero(~last)
        return src, src + 1, self.executed[src]

    def nbytes(self) -> int:
        extra = sum(a.nbytes for a in (self.moves, self.targets) if a is not None)
        return int(self.frames.nbytes + self.actions.nbytes + self.episode_ends.nbytes + self.task.nbytes + extra)
