"""cril: first frames from a task-conditional generator, rolled out by the previous policy and predictor.

p(tau) = rho0(s0) * prod_i pi(a_i | s_i) * p(s_{i+1} | s_i, a_i): the generator
only has to model first frames; the policy picks each action and the predictor
imagines the next frame, until the policy says stop or the task's length cap.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any

import numpy as np
import torch

from crilx.frames import float_to_uint8, to_tensor
from crilx.models.registry import FRAME_GENERATOR, PREDICTOR
from crilx.replay.base import REPLAYS, StageContext
from crilx.replay.diagnostics import save_json, save_replay_diagnostics
from crilx.replay.generative import build_part, fit_once
from crilx.sim.actions import MOVES, NUM_ACTIONS, STOP
from crilx.trajectories import Trajectories


def end_on_argmax(p_stop: np.ndarray, said_stop: np.ndarray, min_length: int) -> tuple[np.ndarray, np.ndarray]:
    """The paper's rule: a trajectory ends with stop on the first frame where stop is the policy's likeliest
    action, else it runs to the cap and ends on a move. On imagined frames, which blur with every step, that
    frame seldom comes.

    p_stop, said_stop: (cap, n) -> (lengths (n,), whether each ends with STOP (n,)).
    """
    cap = p_stop.shape[0]
    said = said_stop.any(0)
    return np.where(said, said_stop.argmax(0), cap - 1) + 1, said


def end_on_peak(p_stop: np.ndarray, said_stop: np.ndarray, min_length: int) -> tuple[np.ndarray, np.ndarray]:
    """A trajectory ends where the policy said stop, else on the frame where p(stop) peaks among those at or
    after the task's shortest demonstration length.

    The previous policy has seen one stop frame per demonstration; its p(stop) on a blurred imagined frame
    stays below the moves', but still rises where the task ends. Ending there keeps replay to the length of
    a real trajectory and gives it the stop the policy must not forget, instead of cap frames of drift.
    """
    cap = p_stop.shape[0]
    first = min(max(int(min_length), 1), cap) - 1
    peak = first + p_stop[first:].argmax(0)
    end = np.where(said_stop.any(0), np.minimum(said_stop.argmax(0), peak), peak)
    return end + 1, np.ones(p_stop.shape[1], dtype=bool)


def end_on_peak_move(p_stop: np.ndarray, said_stop: np.ndarray, min_length: int) -> tuple[np.ndarray, np.ndarray]:
    """Where `end_on_peak` ends, but labelled stop only where the policy said stop; a trajectory cut at its peak
    ends on the move the policy chose there.

    Why: a stop can only end an episode early (Meta-World ends it on success), so a stop label on a frame where
    the task is not done teaches early stops. Once imagined frames keep the scene sharp (the `unet` predictor),
    the peak frame looks like a real mid-task frame, often before the imagined arm has reached its goal, and a
    stop learned there carries over to the real frames of tasks that look alike.
    """
    lengths, _ = end_on_peak(p_stop, said_stop, min_length)
    return lengths, said_stop[lengths - 1, np.arange(p_stop.shape[1])]


IMAGINATION_ENDS = {"argmax": end_on_argmax, "peak": end_on_peak, "peak_move": end_on_peak_move}


def longest_runs(actions: np.ndarray, episode_ends: np.ndarray, num_actions: int = NUM_ACTIONS) -> np.ndarray:
    """(num_actions,) int64: the most times each action was taken in a row within one episode (0: never taken).

    Seven numbers a task, kept when it is learned, like its shortest and longest demonstration: what a leg of the
    task's real trajectories never exceeds.
    """
    out = np.zeros(num_actions, dtype=np.int64)
    start = 0
    for end in np.asarray(episode_ends, dtype=np.int64):
        a = np.asarray(actions[start:end], dtype=np.int64)
        start = int(end)
        if len(a) == 0:
            continue
        cut = np.flatnonzero(np.diff(a)) + 1  # where a new run begins
        bounds = np.concatenate([[0], cut, [len(a)]])
        for b0, b1 in zip(bounds[:-1], bounds[1:], strict=True):
            out[a[b0]] = max(out[a[b0]], b1 - b0)
    return out


def end_on_leg_cap(actions: np.ndarray, lengths: np.ndarray, stops: np.ndarray, runs: np.ndarray,
                   min_length: int) -> tuple[np.ndarray, np.ndarray]:
    """Where an end rule ended each trajectory, or earlier, with stop, on the first frame (at or after the task's
    shortest demonstration length) whose move would make its leg longer than any leg of that move in the task's
    demonstrations (`runs`, from `longest_runs`).

    Why: on an imagined frame nothing says the task is done (in the simulator Meta-World ends the episode the moment
    it is), so the labelling policy goes on with the move it was making. Imagined reach episodes ran to the cap
    with a descent of about 30 moves where no real descent runs more than 9 in a row; executed in the simulator, the
    plans that succeed did so about 24 moves before their imagined end, and the policy trained on them skips the
    level leg before the descent (experiments/replay/README.md, section 18).

    actions: (cap, n) the move chosen on each frame; lengths, stops: (n,) from the end rule -> the same, capped.
    """
    lengths, stops = lengths.copy(), stops.copy()
    run = np.ones(actions.shape[1], dtype=np.int64)
    for t in range(len(actions)):
        if t > 0:
            run = np.where(actions[t] == actions[t - 1], run + 1, 1)
        over = (run > runs[actions[t]]) & (t < lengths) & (t + 1 >= min_length)
        lengths = np.where(over, t + 1, lengths)
        stops = stops | over
    return lengths, stops

# who drives and labels an earlier task's imagined trajectories: "previous", the policy after the last stage (the
# paper's: one policy, relabelling every earlier task each stage), or "learned", the policy as it stood when that
# task was learned (a copy of its weights kept a task), so that a task's labels are not handed down through replay
LABELLERS = ("previous", "learned")

# whose next frames an earlier task's imagined trajectories are drawn with: "previous", the predictor after the last
# stage (the paper's: one predictor, refitted every stage on its own rollouts of the earlier tasks), or "learned", the
# predictor as it stood at the end of that task's own stage, when it had learned the task from real transitions (a
# copy of its weights kept a task). Before the third task the paper's predictor draws reach from what it learned of
# its own reach rollouts, whose late frames lost the goal marker and the arm's outline
# (experiments/replay/README.md, sections 22-26); a kept copy draws every later stage's reach as the first did.
PREDICTOR_WEIGHTS = ("previous", "learned")

# What the predictor learns from after a stage, from (the stage's real demonstrations, them mixed with the imagined
# replay of the earlier tasks, a depth). "mixed": all of it, the paper's; from the second stage on it then learns
# earlier tasks' motion from its own rollouts, and what those rollouts lost (the goal marker, the arm's outline late
# in a reach trajectory) it learns as the motion. "real": the new task's real transitions only, warm-started from
# the last stage's weights: the earlier tasks' scenes stay sharp and their motion is lost (reach's rise:
# experiments/quick_first_frames/cril_predictor_real/). "early": the real transitions and the first `depth` frames
# of each imagined trajectory, where a rollout has compounded least of its error: the earlier tasks' first moves
# kept, their late frames drawn from what the real ones teach.
PREDICTOR_DATA: dict[str, Any] = {
    "mixed": lambda real, mixed, depth: mixed,
    "real": lambda real, mixed, depth: real,
    "early": lambda real, mixed, depth: Trajectories.concat(
        [real, mixed.select(np.flatnonzero(~np.isin(mixed.task, real.task))).head(depth)]),
}


@torch.inference_mode()
def imagine(
    first: np.ndarray, task: int, policy: torch.nn.Module, predictor: Any, cap: int, device: torch.device,
    end: str = "argmax", min_length: int = 1, soft: bool = False, leg_runs: Sequence[int] | None = None,
) -> list[tuple[np.ndarray, ...]]:
    """Roll out every first frame at once, the policy choosing each move and the predictor imagining the
    next frame; `end` (a key of IMAGINATION_ENDS) decides where each trajectory ends and whether its last
    action is STOP.

    first: (n, 64, 64, 3) uint8 -> n pairs (frames (T, 64, 64, 3) uint8, actions (T,) int64); with `soft`,
    triples that add each frame's label as the policy's distribution (T, NUM_ACTIONS) float32, shaped like the
    hard label: on a frame the trajectory goes on from, the moves' probabilities renormalised without stop; on
    a frame it ends with stop, stop alone. `leg_runs` (the task's `longest_runs`): no leg longer than the task's
    longest real one of that move (`end_on_leg_cap`), after whatever `end` decides.
    """
    if end not in IMAGINATION_ENDS:
        raise ValueError(f"imagination end '{end}' is unknown; allowed: {', '.join(IMAGINATION_ENDS)}")
    was = policy.training
    policy.eval()
    n = len(first)
    x = to_tensor(first, device)
    x0 = x
    tasks = torch.full((n,), task, dtype=torch.long, device=device)
    frames = torch.zeros((cap, n, 64, 64, 3), dtype=torch.uint8, device=device)
    actions = torch.zeros((cap, n), dtype=torch.long, device=device)
    p_stop = torch.zeros((cap, n), device=device)
    probs = torch.zeros((cap, n, NUM_ACTIONS), device=device) if soft else None
    said_stop = torch.zeros((cap, n), dtype=torch.bool, device=device)
    alive = torch.ones(n, dtype=torch.bool, device=device)
    moves = torch.as_tensor(MOVES, dtype=torch.float32, device=device)
    moved = torch.zeros((n, 3), device=device)  # the net move since the first frame (a from_first predictor's input)
    for t in range(cap):
        p = policy(x).softmax(1)
        frames[t] = float_to_uint8(x)
        p_stop[t] = p[:, STOP]
        if probs is not None:
            probs[t] = p
        said_stop[t] = alive & (p.argmax(1) == STOP)
        choice = p.clone()
        choice[:, STOP] = -1.0
        actions[t] = choice.argmax(1)  # the frame a trajectory ends on with stop is relabelled STOP below
        alive &= ~said_stop[t]
        if not alive.any() or t == cap - 1:
            break
        moved = moved + moves[actions[t]]
        x = predictor.step(x, actions[t], tasks, x0, moved)
    policy.train(was)
    f, a = frames.cpu().numpy(), actions.cpu().numpy()
    ln, stops = IMAGINATION_ENDS[end](p_stop.cpu().numpy(), said_stop.cpu().numpy(), min_length)
    if leg_runs is not None:
        ln, stops = end_on_leg_cap(a, ln, stops, np.asarray(leg_runs), min_length)
    q = None if probs is None else _move_distribution(probs.cpu().numpy())
    out: list[tuple[np.ndarray, ...]] = []
    for i in range(n):
        acts = a[: ln[i], i].copy()
        targets = None if q is None else q[: ln[i], i].copy()
        if stops[i]:
            acts[-1] = STOP
            if targets is not None:
                targets[-1] = np.eye(NUM_ACTIONS, dtype=np.float32)[STOP]
        out.append((f[: ln[i], i], acts) if targets is None else (f[: ln[i], i], acts, targets))
    return out


def _move_distribution(p: np.ndarray) -> np.ndarray:
    """(..., NUM_ACTIONS) policy probabilities -> the same over the moves alone (stop's mass dropped, renormalised):
    a frame that an imagined trajectory goes on from is labelled a move, softly as it is labelled hard."""
    q = p.astype(np.float32).copy()
    q[..., STOP] = 0.0
    return q / np.maximum(q.sum(-1, keepdims=True), 1e-12)


@REPLAYS.register("cril")
class CRIL:
    needs = (FRAME_GENERATOR, PREDICTOR)
    keeps_real_data = False
    offline = False

    def __init__(self, cfg, num_tasks: int, device: torch.device, seed: int, length_margin: float,
                 imagine_end: str = "argmax", episode_factor: int = 1, soft_labels: bool = False,
                 labeller: str = "previous", leg_cap: bool = False, predictor_data: str = "mixed",
                 predictor_depth: int = 20, predictor_weights: str = "previous") -> None:
        """`episode_factor` k: each earlier task is replayed as k x (the new task's demonstrations) imagined
        trajectories (1: as many as a rehearsal memory holds, the parity rule). The policy's budget stays the same;
        more first frames only spread that budget over more of the generator's scenes. `soft_labels`: each imagined
        frame is labelled with the previous policy's distribution over the moves (distillation), not only its
        likeliest move, so the new policy is taught how sure the old one was where an imagined frame is ambiguous.
        `labeller` (one of LABELLERS): with "learned", each earlier task is imagined and labelled by the policy as
        it was when that task was learned, its one real stage, instead of by a policy that has since learned it
        again from replay only. `leg_cap`: no imagined leg longer than the task's longest real one of that move
        (`end_on_leg_cap`). `predictor_data` (a key of PREDICTOR_DATA): what the predictor learns from;
        `predictor_depth`: the imagined frames a trajectory it keeps with "early". `predictor_weights` (one of
        PREDICTOR_WEIGHTS): with "learned", each earlier task's next frames are drawn by the predictor as it was at
        the end of that task's own stage, as `labeller` does for the policy."""
        self.device = device
        self.generator, self.gen_budget = build_part(cfg, FRAME_GENERATOR, num_tasks, device, seed)
        self.predictor, self.pred_budget = build_part(cfg, PREDICTOR, num_tasks, device, seed + 7,
                                                      num_actions=NUM_ACTIONS)
        self.length_margin = float(length_margin)
        if imagine_end not in IMAGINATION_ENDS:
            raise ValueError(f"replay.imagine_end={imagine_end} is unknown; allowed: {', '.join(IMAGINATION_ENDS)}")
        self.imagine_end = imagine_end
        if int(episode_factor) < 1:
            raise ValueError(f"replay.episode_factor={episode_factor} must be a whole number of at least 1")
        self.episode_factor = int(episode_factor)
        self.soft_labels = bool(soft_labels)
        if labeller not in LABELLERS:
            raise ValueError(f"replay.labeller={labeller} is unknown; allowed: {', '.join(LABELLERS)}")
        self.labeller = labeller
        self.leg_cap = bool(leg_cap)
        if predictor_data not in PREDICTOR_DATA:
            raise ValueError(f"replay.predictor_data={predictor_data} is unknown; allowed: {', '.join(PREDICTOR_DATA)}")
        self.predictor_data = predictor_data
        if int(predictor_depth) < 2:
            raise ValueError(f"replay.predictor_depth={predictor_depth} is invalid; allowed: a whole number >= 2 "
                             "(one imagined transition a trajectory)")
        self.predictor_depth = int(predictor_depth)
        if predictor_weights not in PREDICTOR_WEIGHTS:
            raise ValueError(f"replay.predictor_weights={predictor_weights} is unknown; allowed: "
                             f"{', '.join(PREDICTOR_WEIGHTS)}")
        self.predictor_weights = predictor_weights
        self.learned_predictor: dict[int, dict[str, torch.Tensor]] = {}  # predictor_weights=learned: per task
        self.learned: dict[int, dict[str, torch.Tensor]] = {}  # labeller=learned: per task, the policy's weights
        self.caps: dict[int, int] = {}  # per learned task: the longest demonstration, the rollout cap
        self.shortest: dict[int, int] = {}  # per learned task: the shortest demonstration
        self.runs: dict[int, list[int]] = {}  # per learned task: the longest run of each action (`longest_runs`)

    def before_task(self, ctx: StageContext) -> Trajectories:
        if self.labeller == "learned" and not ctx.last:
            # the policy still has the weights it ended the last stage with; this stage moves them on
            self._keep(self.learned, ctx.policy.state_dict())
        parts = []
        for task in sorted(self.caps):
            first = self.generator.sample(self.episode_factor * ctx.new_episodes, task)
            cap = max(2, int(round(self.caps[task] * self.length_margin)))
            episodes = imagine(first, task, self._labeller(task, ctx.policy), self._predictor(task), cap, self.device,
                               self.imagine_end, min(self.shortest.get(task, 1), cap), soft=self.soft_labels,
                               leg_runs=self.runs[task] if self.leg_cap else None)
            parts.append(Trajectories.from_episodes(episodes, task, replayed=True))
        replay = Trajectories.concat(parts)
        save_replay_diagnostics(ctx.diag_dir, replay, ctx.task_names)
        return replay

    def _labeller(self, task: int, policy: torch.nn.Module) -> torch.nn.Module:
        """The policy that imagines and labels `task`: the current one, or a copy set to the weights it had when
        `task` was learned (the current one itself for the last stage's tasks, whose weights it still has)."""
        if self.labeller == "previous" or task not in self.learned:
            return policy
        return _with_weights(policy, self.learned[task])

    def _predictor(self, task: int) -> Any:
        """The predictor that draws `task`'s next frames: the current one, or a copy whose network has the weights it
        had at the end of `task`'s own stage (the current predictor itself for the tasks of its last fit). Only the
        network is copied: imagining reads nothing else, and the optimiser and random stream stay the live one's."""
        if self.predictor_weights == "previous" or task not in self.learned_predictor:
            return self.predictor
        kept = copy.copy(self.predictor)
        kept.net = _with_weights(self.predictor.net, self.learned_predictor[task])
        return kept

    def after_task(self, ctx: StageContext, real: Trajectories, mixed: Trajectories) -> dict[str, dict]:
        for task in ctx.tasks:
            own = real.of_task(task)
            self.caps[task], self.shortest[task] = int(own.lengths.max()), int(own.lengths.min())
            self.runs[task] = longest_runs(own.actions, own.episode_ends).tolist()
        if ctx.last:
            return {}  # nothing is replayed after the last task; training now would only cost time
        if self.predictor_weights == "learned":
            # the predictor still has the weights its last fit ended on; this fit moves them on
            self._keep(self.learned_predictor, self.predictor.net.state_dict(), skip=ctx.tasks)
        first = mixed.first_frames()
        g = fit_once(ctx, self.generator, self.gen_budget, "generator", (first, mixed.task), lambda n, b:
                     self.generator.fit(first, mixed.task, n, b, progress=ctx.progress, log=ctx.log))
        seen = PREDICTOR_DATA[self.predictor_data](real, mixed, self.predictor_depth)
        p = fit_once(ctx, self.predictor, self.pred_budget, "predictor", (seen,), lambda n, b:
                     self.predictor.fit(seen, n, b, progress=ctx.progress, log=ctx.log))
        if ctx.heldout is not None:
            errors = {ctx.task_names[t]: self.predictor.open_loop_error(ctx.heldout(t)) for t in ctx.tasks}
            save_json(ctx.diag_dir, "predictor_open_loop.json", errors)
            for name, e in errors.items():
                ctx.log({"event": "predictor_open_loop", "task": name, **_flat(e)})
        return {"generator": g, "predictor": p}

    def _keep(self, kept: dict[int, dict[str, torch.Tensor]], weights: dict[str, torch.Tensor],
              skip: Sequence[int] = ()) -> None:
        """A copy of `weights` for every task learned so far that has none yet but those in `skip`: the tasks of
        the stage or fit those weights ended, whose copy is taken only now that the model is about to move on.
        Until then the live model serves them, so no task's weights are ever held twice."""
        for task in sorted(self.caps):
            if task not in kept and task not in skip:
                kept[task] = {k: v.detach().cpu().clone() for k, v in weights.items()}

    def state_dict(self) -> dict[str, Any]:
        return {"generator": self.generator.state_dict(), "predictor": self.predictor.state_dict(),
                "caps": dict(self.caps), "shortest": dict(self.shortest), "runs": dict(self.runs),
                "learned": dict(self.learned), "learned_predictor": dict(self.learned_predictor)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.generator.load_state_dict(state["generator"])
        self.predictor.load_state_dict(state["predictor"])
        self.caps = {int(k): int(v) for k, v in state["caps"].items()}
        self.shortest = {int(k): int(v) for k, v in state.get("shortest", {}).items()}
        self.runs = {int(k): [int(x) for x in v] for k, v in state.get("runs", {}).items()}
        self.learned = {int(k): v for k, v in state.get("learned", {}).items()}
        self.learned_predictor = {int(k): v for k, v in state.get("learned_predictor", {}).items()}

    def memory_bytes(self) -> int:
        kept = sum(t.numel() * t.element_size()
                   for w in [*self.learned.values(), *self.learned_predictor.values()] for t in w.values())
        return int(self.generator.memory_bytes() + self.predictor.memory_bytes() + kept)


def _with_weights(module: torch.nn.Module, weights: dict[str, torch.Tensor]) -> torch.nn.Module:
    """A copy of `module` set to `weights` (a kept state dict), leaving `module` as it is."""
    kept = copy.deepcopy(module)
    kept.load_state_dict(weights)
    return kept


def _flat(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}_"))
        elif isinstance(v, (int, float)):
            out[f"{prefix}{k}"] = v
    return out
