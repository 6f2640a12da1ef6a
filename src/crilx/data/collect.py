"""Collect expert demonstrations into the store: only what is missing, in parallel, resumable.

Attempt k of a spec always resets with `episode_seed(spec.seed, task, "demo", k)` and the
store keeps the first `spec.episodes` successful attempts in attempt order. Which attempts
succeed depends only on the seed, so the result is the same for any number of workers and
after any interruption: every finished attempt is saved at once to `<key>.partial/`, and a
rerun picks up from there.
"""

from __future__ import annotations

import shutil
import sys
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from contextlib import ExitStack
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from filelock import Timeout

from crilx.data.seeds import episode_seed
from crilx.data.store import DemoSpec, DemoStore, StoreError
from crilx.io import atomic_write
from crilx.parallel import spawn_context
from crilx.sim.actions import NUM_ACTIONS
from crilx.sim.env import DiscreteEnv, EnvSettings
from crilx.sim.render import ensure_backend
from crilx.sim.rollout import Episode
from crilx.trajectories import Trajectories

# ---------------------------------------------------------------------------------------------
# worker side: one env per process, rebuilt only when the task (or its settings) changes


_CACHED: tuple[tuple[str, EnvSettings, bool], DiscreteEnv, Any] | None = None


def _env_and_expert(task: str, settings: EnvSettings, render: bool) -> tuple[DiscreteEnv, Any]:
    global _CACHED
    key = (task, settings, render)
    if _CACHED is not None and _CACHED[0] == key:
        return _CACHED[1], _CACHED[2]
    _close_cached()
    from crilx.experts import make_expert

    env, expert = DiscreteEnv(task, settings, render=render), make_expert(task)
    _CACHED = (key, env, expert)
    return env, expert


def _close_cached() -> None:
    global _CACHED
    if _CACHED is not None:
        _CACHED[1].close()
        _CACHED = None


@dataclass(frozen=True)
class _Job:
    task: str
    env: EnvSettings
    expert_version: str
    index: int
    seed: int
    out: str  # where the attempt's .npz goes
    dart_noise: float = 0.0


@dataclass(frozen=True)
class _Result:
    index: int
    success: bool
    length: int


def _attempt(job: _Job) -> _Result:
    """Run one expert attempt and save it; the frames travel through the file, not back through a pipe."""
    from crilx.experts.base import run_expert

    env, expert = _env_and_expert(job.task, job.env, True)
    if expert.version != job.expert_version:
        raise RuntimeError(
            f"expert for '{job.task}' is version {expert.version}, the spec asks for {job.expert_version}"
        )
    ep = run_expert(env, expert, job.seed, perturb=dart_perturbation(job.dart_noise, job.seed))
    _save_attempt(Path(job.out), ep)
    return _Result(job.index, ep.success, ep.length)


def dart_perturbation(noise: float, seed: int) -> Callable[[int], int] | None:
    """DART (Laskey et al., 2017): with probability `noise` a move the expert decides is replaced by a random
    other move, and the expert's decision is kept as the label.

    Why: a policy's own small errors take it to states no clean demonstration visits (the reach gripper a few
    centimetres off the goal's camera ray), where it has never seen the correction. Under noise the expert is
    seen correcting from exactly such states. The draws are seeded by the attempt's seed, so which attempts
    succeed still depends only on the seed. None when `noise` is 0: the expert's moves are executed as decided.
    """
    if not noise:
        return None
    rng = np.random.default_rng([int(seed) & 0xFFFFFFFF, 0xDA27])

    def perturb(move: int) -> int:
        if rng.random() >= noise:
            return move
        others = [m for m in range(1, NUM_ACTIONS) if m != move]
        return int(others[rng.integers(len(others))])

    return perturb


def _save_attempt(path: Path, ep: Episode) -> None:
    # failed attempts keep no frames: only their outcome matters for a resume
    frames = ep.frames if ep.success else ep.frames[:0]
    moves = {} if ep.moves is None else {"moves": ep.moves}
    atomic_write(
        path,
        lambda f: np.savez(f, frames=frames, actions=ep.actions, success=ep.success, seed=ep.seed, length=ep.length,
                           **moves),
    )


def _check(task: str, settings: EnvSettings, seed: int) -> tuple[bool, int]:
    from crilx.experts.base import run_expert

    env, expert = _env_and_expert(task, settings, False)
    ep = run_expert(env, expert, seed)
    return ep.success, ep.length


# ---------------------------------------------------------------------------------------------
# parent side


class _InlineExecutor(Executor):
    """Runs each job at submit time in this process: no start-up cost for one worker."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        fut: Future = Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as e:  # noqa: BLE001  (handed to the caller through the future)
            fut.set_exception(e)
        return fut

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        _close_cached()


def _executor(workers: int) -> Executor:
    if workers <= 1:
        return _InlineExecutor()
    ensure_backend()  # probe once here; spawned workers inherit the choice through the environment
    return ProcessPoolExecutor(max_workers=workers, mp_context=spawn_context())


@dataclass
class _Collection:
    """The attempts of one spec: which finished (index -> success) and which are running."""

    spec: DemoSpec
    task_id: int
    partial: Path
    done: dict[int, bool] = field(default_factory=dict)
    running: set[int] = field(default_factory=set)
    bar: Any = None

    def resume(self) -> None:
        self.partial.mkdir(parents=True, exist_ok=True)
        for f in self.partial.glob("attempt-*.npz"):
            try:
                with np.load(f) as z:
                    index, success, seed = int(f.stem.split("-")[1]), bool(z["success"]), int(z["seed"])
            except Exception:  # noqa: BLE001  (unreadable: redo that attempt)
                f.unlink(missing_ok=True)
                continue
            if seed == self.seed_of(index):
                self.done[index] = success

    def seed_of(self, index: int) -> int:
        return episode_seed(self.spec.seed, self.spec.task, "demo", index)

    def attempt_path(self, index: int) -> Path:
        return self.partial / f"attempt-{index:06d}.npz"

    @property
    def successes(self) -> int:
        return sum(self.done.values())

    def kept(self) -> list[int] | None:
        """The first `episodes` successes if every attempt before them has finished, else None."""
        kept: list[int] = []
        k = 0
        while len(kept) < self.spec.episodes:
            if k not in self.done:
                return None
            if self.done[k]:
                kept.append(k)
            k += 1
        return kept

    def wants_more(self) -> bool:
        # optimistic: assume running attempts succeed; a failure makes room for one more
        return self.kept() is None and self.successes + len(self.running) < self.spec.episodes

    def next_job(self) -> _Job:
        k = 0
        while k in self.done or k in self.running:
            k += 1
        self.running.add(k)
        s = self.spec
        return _Job(s.task, s.env, s.expert_version, k, self.seed_of(k), str(self.attempt_path(k)), s.dart_noise)


def _finish(store: DemoStore, c: _Collection, kept: list[int]) -> Trajectories:
    episodes = []
    for k in kept:
        with np.load(c.attempt_path(k)) as z:
            episodes.append(Episode(z["frames"], z["actions"], True, int(z["seed"]),
                                    z["moves"] if "moves" in z.files else None))
    store.write(c.spec, episodes, attempted=kept[-1] + 1, extra={"seed_purpose": "demo"})
    shutil.rmtree(c.partial, ignore_errors=True)
    return store.load(c.spec, c.task_id)


def _run(
    store: DemoStore,
    todo: list[tuple[int, DemoSpec]],
    workers: int,
    progress: bool,
    release: Callable[[DemoSpec], None],
) -> dict[int, Trajectories]:
    """Collect every spec in `todo` through one pool, finishing each as soon as its attempts allow."""
    from tqdm import tqdm

    from crilx.train.progress import stderr_is_terminal

    live = progress and stderr_is_terminal()  # elsewhere: one line per task when it is done, not a redrawn bar
    out: dict[int, Trajectories] = {}
    cols = [_Collection(spec, i, store.partial_path(spec)) for i, spec in todo]
    for pos, c in enumerate(cols):
        c.resume()
        c.bar = tqdm(
            total=c.spec.episodes, initial=min(c.successes, c.spec.episodes), desc=c.spec.task, unit="ep",
            position=pos, disable=not live, file=sys.stderr, leave=True, dynamic_ncols=True,
        )  # fmt: skip
    pending: dict[Future, _Collection] = {}
    depth = max(1, workers) * 2  # keep every worker busy while the parent saves a finished store
    ex = _executor(workers)
    try:
        while True:
            for c in cols:
                if c.task_id not in out and c.kept() is not None:
                    out[c.task_id] = _finish(store, c, c.kept())
                    c.bar.close()
                    if progress and not live:
                        print(f"{c.spec.task}: {c.spec.episodes} episodes kept of {len(c.done)} attempts",
                              file=sys.stderr, flush=True)
                    release(c.spec)
            open_cols = [c for c in cols if c.task_id not in out]
            if not open_cols:
                return out
            for c in open_cols:  # in spec order, so a worker mostly stays on one task
                while len(pending) < depth and c.wants_more():
                    job = c.next_job()
                    pending[ex.submit(_attempt, job)] = c
            if not pending:
                raise RuntimeError("collection stalled with nothing running")  # unreachable by construction
            finished, _ = wait(list(pending), return_when=FIRST_COMPLETED)
            for fut in finished:
                c = pending.pop(fut)
                r: _Result = fut.result()
                c.running.discard(r.index)
                c.done[r.index] = r.success
                c.bar.n = min(c.successes, c.spec.episodes)
                c.bar.set_postfix(attempts=len(c.done), failed=len(c.done) - c.successes, refresh=True)
    finally:
        ex.shutdown(wait=True, cancel_futures=True)
        for c in cols:
            if c.bar is not None:
                c.bar.close()


def collect(
    specs: list[DemoSpec], store: DemoStore, workers: int = 2, progress: bool = True
) -> dict[str, Trajectories]:
    """The demonstrations of every spec, keyed by task; episodes carry the spec's position as task id.

    A valid store is loaded at once; a missing or corrupt one is (re)collected. A spec another
    process is collecting is waited for and then read, so shared demonstrations are collected once.
    """
    tasks = [s.task for s in specs]
    if len(set(tasks)) != len(tasks):
        raise ValueError(f"each task may appear once in a collection, got {tasks}")
    if any(s.source != "metaworld" for s in specs):
        raise ValueError("only Meta-World specs can be collected; imported data is read with load_imported")
    loaded: dict[int, Trajectories] = {}
    missing: list[tuple[int, DemoSpec]] = []
    for i, spec in enumerate(specs):
        try:
            loaded[i] = store.load(spec, i)
        except StoreError:
            missing.append((i, spec))
    mine, theirs, locks = [], [], {}

    def release(spec: DemoSpec) -> None:  # as soon as a store is written, so that waiting processes read it
        lock = locks.pop(spec.key(), None)
        if lock is not None:
            lock.release()

    with ExitStack() as stack:
        stack.callback(lambda: [locks.pop(k).release() for k in list(locks)])
        for i, spec in missing:  # never block while holding a lock: take what is free, wait for the rest later
            lock = store.lock(spec)
            try:
                lock.acquire(timeout=0)
            except Timeout:
                theirs.append((i, spec))
                continue
            locks[spec.key()] = lock
            try:  # finished by someone else between our check and the lock
                loaded[i] = store.load(spec, i)
                release(spec)
            except StoreError:
                mine.append((i, spec))
        loaded.update(_run(store, mine, workers, progress, release))
    for i, spec in theirs:
        with store.lock(spec):  # blocks until the other process has written it (or died)
            try:
                loaded[i] = store.load(spec, i)
            except StoreError:
                loaded.update(_run(store, [(i, spec)], workers, progress, lambda s: None))
    return {specs[i].task: loaded[i] for i in sorted(loaded)}


# ---------------------------------------------------------------------------------------------
# expert checks (the specs a training config asks for are made by crilx.sources.specs_from_config)


def expert_report(
    tasks: list[str],
    episodes: int,
    seed: int = 0,
    workers: int = 2,
    env: EnvSettings | None = None,
    progress: bool = False,
) -> list[dict[str, Any]]:
    """Per task: the expert's success rate and episode lengths on `episodes` fresh resets.

    Uses the seed purpose "check" (never the demonstrations' scenes) and physics only, since
    success does not depend on the camera. Lengths are those of successful episodes.
    """
    from crilx.experts import make_expert

    env = env or EnvSettings()
    for t in tasks:
        make_expert(t)  # an unknown task fails here, before any process starts
    jobs = [(t, k) for t in tasks for k in range(episodes)]
    ex = _executor(workers)
    try:
        futs = [ex.submit(_check, t, env, episode_seed(seed, t, "check", k)) for t, k in jobs]
        from crilx.train.progress import progress_bar

        results = [
            f.result() for f in progress_bar(futs, "expert check", progress, unit="ep")
        ]
    finally:
        ex.shutdown(wait=True, cancel_futures=True)
    report = []
    for i, t in enumerate(tasks):
        rs = results[i * episodes : (i + 1) * episodes]
        lens = [n for ok, n in rs if ok]
        report.append(
            {
                "task": t,
                "success_rate": (len(lens) / len(rs)) if rs else 0.0,
                "mean_len": float(np.mean(lens)) if lens else None,
                "min_len": int(min(lens)) if lens else None,
                "max_len": int(max(lens)) if lens else None,
            }
        )
    return report
