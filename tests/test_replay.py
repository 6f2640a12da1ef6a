"""CRIL's imagined trajectories end with stop or at the cap; replay diagnostics are written."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from conftest import run_tiny, tiny_config
from crilx.replay.cril import end_on_argmax, end_on_leg_cap, end_on_peak, end_on_peak_move, imagine, longest_runs
from crilx.sim.actions import STOP


class _ScriptedPolicy(torch.nn.Module):
    """Says +x until a frame is bright enough, then stop: lets the test control trajectory lengths."""

    def forward(self, x):
        logits = torch.zeros(len(x), 7)
        bright = x.mean(dim=(1, 2, 3)) > 0.0
        logits[bright, STOP] = 1.0
        logits[~bright, 1] = 1.0
        return logits


class _BrightenPredictor:
    def step(self, frames, actions, task_ids, first=None, moved=None):
        return (frames + 0.25).clamp(-1, 1)


def test_imagined_trajectories_end_with_stop_or_at_the_cap():
    first = np.stack([np.full((64, 64, 3), v, np.uint8) for v in (0, 100, 200)])
    episodes = imagine(first, 0, _ScriptedPolicy(), _BrightenPredictor(), cap=3, device=torch.device("cpu"))
    lengths = [len(a) for _, a in episodes]
    assert lengths == [3, 2, 1]
    for frames, actions in episodes:
        assert frames.dtype == np.uint8 and frames.shape[1:] == (64, 64, 3) and len(frames) == len(actions)
        assert actions[-1] == STOP or len(actions) == 3
    assert episodes[0][1].tolist() == [1, 1, 1]  # reached the cap without stopping


def test_peak_end_stops_where_p_stop_peaks_after_the_shortest_demonstration():
    p_stop = np.array([[0.30, 0.1, 0.1], [0.10, 0.4, 0.2], [0.05, 0.2, 0.3], [0.20, 0.1, 0.25]])
    said = np.zeros_like(p_stop, dtype=bool)
    said[1, 1] = True  # the second trajectory's policy said stop on frame 2
    lengths, stops = end_on_peak(p_stop, said, min_length=1)
    assert lengths.tolist() == [1, 2, 3] and stops.all()
    lengths, _ = end_on_peak(p_stop, said, min_length=3)  # no end before the shortest demonstration
    assert lengths.tolist() == [4, 2, 3]
    lengths, stops = end_on_argmax(p_stop, said, min_length=3)
    assert lengths.tolist() == [4, 2, 4] and stops.tolist() == [False, True, False]
    lengths, stops = end_on_peak_move(p_stop, said, min_length=3)  # the peak's lengths, stop only where said
    assert lengths.tolist() == [4, 2, 3] and stops.tolist() == [False, True, False]


def test_longest_runs_counts_each_action_in_a_row_within_an_episode_not_across_two():
    actions = np.array([5, 5, 5, 3, 3, 0, 3, 3, 3, 3, 6, 0])  # two episodes: ends at 6 and 12
    runs = longest_runs(actions, np.array([6, 12]))
    assert runs.tolist() == [1, 0, 0, 4, 0, 3, 1]
    assert longest_runs(np.array([3, 3]), np.array([1, 2])).tolist()[3] == 1  # episodes split a run


def test_leg_cap_ends_where_a_move_would_run_longer_than_in_any_demonstration():
    runs = np.array([1, 2, 2, 3, 0, 3, 2])  # the longest real runs: +x 2, +y 3, -z 2; -y never
    actions = np.array([[5, 5, 5], [5, 5, 5], [6, 3, 6], [6, 3, 6], [6, 3, 4], [6, 3, 6]])  # (cap 6, 3 trajectories)
    lengths, stops = np.array([6, 6, 3]), np.array([False, False, True])
    capped, capped_stops = end_on_leg_cap(actions, lengths, stops, runs, min_length=1)
    # first: -z for a third time on frame 5; second: +y a fourth time on frame 6; third: already ended at 3
    assert capped.tolist() == [5, 6, 3] and capped_stops.tolist() == [True, True, True]
    late, _ = end_on_leg_cap(actions, lengths, stops, runs, min_length=6)  # no end before the shortest demonstration
    assert late.tolist() == [6, 6, 3]
    never = np.array([[4], [1]])  # a move the task's demonstrations never make ends the trajectory at once
    assert end_on_leg_cap(never, np.array([2]), np.array([False]), runs, min_length=1)[0].tolist() == [1]


def test_imagined_trajectories_with_a_leg_cap_end_with_stop_where_the_leg_runs_too_long():
    first = np.full((2, 64, 64, 3), 0, np.uint8)
    runs = np.array([1, 3, 0, 0, 0, 0, 0])  # +x at most three times in a row
    episodes = imagine(first, 0, _PeakingPolicy(), _BrightenPredictor(), cap=8, device=torch.device("cpu"),
                       leg_runs=runs)
    assert [a.tolist() for _, a in episodes] == [[1, 1, 1, STOP]] * 2
    soft = imagine(first, 0, _PeakingPolicy(), _BrightenPredictor(), cap=8, device=torch.device("cpu"),
                   leg_runs=runs, soft=True)
    assert soft[0][2][-1].tolist() == np.eye(7)[STOP].tolist()


class _PeakingPolicy(torch.nn.Module):
    """Always prefers +x, with p(stop) highest on frames of brightness near 0: the end is never argmax."""

    def forward(self, x):
        logits = torch.zeros(len(x), 7)
        logits[:, 1] = 3.0
        logits[:, STOP] = 2.0 - 10.0 * x.mean(dim=(1, 2, 3)) ** 2
        return logits


def test_imagined_trajectories_end_on_the_p_stop_peak_with_a_stop_label():
    first = np.full((2, 64, 64, 3), 0, np.uint8)  # -1 in [-1, 1]: brightness 0 after four +0.25 steps
    episodes = imagine(first, 0, _PeakingPolicy(), _BrightenPredictor(), cap=8, device=torch.device("cpu"),
                       end="peak", min_length=2)
    for _, actions in episodes:
        assert len(actions) == 5 and actions.tolist() == [1, 1, 1, 1, STOP]
    plain = imagine(first, 0, _PeakingPolicy(), _BrightenPredictor(), cap=8, device=torch.device("cpu"))
    assert [len(a) for _, a in plain] == [8, 8] and plain[0][1][-1] == 1
    with pytest.raises(ValueError, match="allowed: argmax, peak"):
        imagine(first, 0, _PeakingPolicy(), _BrightenPredictor(), cap=8, device=torch.device("cpu"), end="soon")


def test_cril_run_writes_its_diagnostics(tmp_path):
    out = run_tiny(tmp_path, "cril")
    diag = tmp_path / "out" / "cril" / "replay"
    assert (diag / "task2" / "first_frames.png").stat().st_size > 0
    assert (diag / "task1" / "predictor_open_loop.json").exists()
    stats = out["replay_stats"][1]
    assert stats["replay_episodes"] == 3 and sum(stats["replay_actions"]) == stats["replay_frames"]
    assert out["memory_bytes"] > 0


def test_cril_replays_episode_factor_times_the_new_tasks_demonstrations(tmp_path):
    out = run_tiny(tmp_path, "cril", "replay.episode_factor=2")
    assert out["replay_stats"][1]["replay_episodes"] == 6


def test_a_replay_factor_below_one_is_refused(tmp_path):
    from crilx.config import ConfigError
    from crilx.validate import validate

    with pytest.raises(ConfigError, match="replay.episode_factor=0 is invalid"):
        validate(tiny_config(tmp_path, "cril", "replay.episode_factor=0"))


def test_soft_labels_are_the_policys_move_distribution_with_the_hard_label_as_argmax():
    first = np.full((3, 64, 64, 3), 40, np.uint8)
    hard = imagine(first, 0, _PeakingPolicy(), _BrightenPredictor(), cap=8, device=torch.device("cpu"), end="peak",
                   min_length=2)
    soft = imagine(first, 0, _PeakingPolicy(), _BrightenPredictor(), cap=8, device=torch.device("cpu"), end="peak",
                   min_length=2, soft=True)
    for (f, a), (g, b, q) in zip(hard, soft):
        assert np.array_equal(f, g) and np.array_equal(a, b)
        assert q.shape == (len(b), 7) and np.allclose(q.sum(1), 1.0)
        assert np.array_equal(q.argmax(1), b)  # the soft label's likeliest action is the hard one
        assert np.all(q[:-1, STOP] == 0.0) and q[-1, STOP] == 1.0  # the trajectory goes on from every frame but its last


def test_soft_targets_travel_with_their_frames_and_real_frames_get_one_hot():
    from crilx.trajectories import Trajectories

    f = np.zeros((2, 64, 64, 3), np.uint8)
    q = np.array([[0.0, 0.6, 0.4, 0, 0, 0, 0], [1.0, 0, 0, 0, 0, 0, 0]], np.float32)
    replay = Trajectories.from_episodes([(f, np.array([1, 0]), q)], 0, replayed=True)
    real = Trajectories.from_episodes([(f[:1], np.array([3]))], 1)
    mixed = Trajectories.concat([real, replay])
    assert mixed.targets.shape == (3, 7) and mixed.targets[0, 3] == 1.0 and mixed.targets[0].sum() == 1.0
    assert np.array_equal(mixed.targets[1:], q)
    assert np.array_equal(mixed.of_task(0).targets, q) and mixed.of_task(1).targets.shape == (1, 7)
    assert Trajectories.concat([real, real]).targets is None  # nothing soft: the container is as it was
    with pytest.raises(ValueError, match="with and without soft labels"):
        Trajectories.from_episodes([(f, np.array([1, 0]), q), (f[:1], np.array([3]))], 0)


def test_the_trainer_learns_a_soft_label_not_its_argmax():
    """Against a 0.7 / 0.3 target a policy must settle near 0.7, where hard labels would drive it towards 1. One frame
    sixteen times, so the optimum is that one distribution; at lr 1e-3 six seeds end at 0.70 to the second digit,
    where at 1e-2 Adam's steps over 12,288 weights swing the logits past it (0.43 to 0.88 over the same seeds, and
    the test then passed or failed with the CPU's arithmetic; AMD EPYC with AVX-512)."""
    from crilx.train.augment import AugmentConfig
    from crilx.train.policy_trainer import PolicyTrainer
    from crilx.trajectories import Trajectories

    torch.manual_seed(0)
    policy = torch.nn.Sequential(torch.nn.Flatten(), torch.nn.Linear(3 * 64 * 64, 7))
    frames = np.repeat(np.random.default_rng(0).integers(0, 255, (1, 64, 64, 3), dtype=np.uint8), 16, 0)
    q = np.zeros((16, 7), np.float32)
    q[:, 1], q[:, 2] = 0.7, 0.3
    data = Trajectories.from_episodes([(frames, np.ones(16, np.int64), q)], 0, replayed=True)
    off = AugmentConfig(erasing_p=0.0, jitter=0.0, noise_std=0.0, blur_p=0.0)
    PolicyTrainer(policy, 1e-3, off, torch.device("cpu"), seed=0).fit(data, 300, 16)
    with torch.no_grad():
        p = policy(torch.from_numpy(frames).permute(0, 3, 1, 2).float() / 127.5 - 1).softmax(1).mean(0)
    assert abs(float(p[1]) - 0.7) < 0.05 and abs(float(p[2]) - 0.3) < 0.05


def test_cril_runs_with_soft_labels(tmp_path):
    out = run_tiny(tmp_path, "cril", "replay.soft_labels=true")
    assert out["replay_stats"][1]["replay_episodes"] == 3


@pytest.mark.parametrize("method", ["dgr", "tdgr"])
def test_state_and_trajectory_replay_take_soft_labels_too(tmp_path, method):
    """dgr and tdgr label their replay with the same previous policy as cril, so the same option is theirs."""
    from crilx.replay.generative import label_frames, labelled

    frames = np.random.default_rng(0).integers(0, 255, (5, 64, 64, 3), dtype=np.uint8)
    policy = torch.nn.Sequential(torch.nn.Flatten(), torch.nn.Linear(3 * 64 * 64, 7))
    actions, q = labelled(policy, frames, torch.device("cpu"), soft=True)
    assert np.array_equal(actions, label_frames(policy, frames, torch.device("cpu")))
    assert q.shape == (5, 7) and np.allclose(q.sum(1), 1.0) and np.array_equal(q.argmax(1), actions)
    out = run_tiny(tmp_path, method, "replay.soft_labels=true")
    assert out["replay_stats"][1]["replay_frames"] > 0


class _BiasPolicy(torch.nn.Module):
    """The same logits on every frame: its weights alone say which move it imagines."""

    def __init__(self, move: int) -> None:
        super().__init__()
        self.bias = torch.nn.Parameter(torch.zeros(7))
        with torch.no_grad():
            self.bias[move] = 5.0

    def forward(self, x):
        return self.bias.expand(len(x), 7)


def test_the_learned_labeller_imagines_a_task_with_the_weights_it_was_learned_with(tmp_path):
    from crilx.replay.cril import CRIL

    cfg = tiny_config(tmp_path, "cril", "replay.labeller=learned")
    cril = CRIL(cfg, 2, torch.device("cpu"), 0, 1.0, labeller="learned")
    then, now = _BiasPolicy(1), _BiasPolicy(2)  # +x when task 0 was learned, -x after a later stage
    cril.learned[0] = {k: v.clone() for k, v in then.state_dict().items()}
    first = np.zeros((2, 64, 64, 3), np.uint8)

    def label(policy):
        return imagine(first, 0, policy, _BrightenPredictor(), cap=3, device=torch.device("cpu"))[0][1]

    assert label(cril._labeller(0, now)).tolist() == [1, 1, 1]  # the kept weights, not the current policy's
    assert now.bias.argmax().item() == 2  # the current policy is left as it is
    assert cril._labeller(0, now) is not now
    cril.labeller = "previous"  # the paper's: the current policy itself
    assert cril._labeller(0, now) is now
    with pytest.raises(ValueError, match="replay.labeller=oldest is unknown; allowed: previous, learned"):
        CRIL(cfg, 2, torch.device("cpu"), 0, 1.0, labeller="oldest")


def test_a_cril_run_that_keeps_the_learned_models_holds_one_copy_a_task_the_live_ones_have_moved_on_from(tmp_path):
    three = "task_sequence.limit=3"
    previous = run_tiny(tmp_path / "a", "cril", three)
    learned = run_tiny(tmp_path / "b", "cril", three, "replay.labeller=learned", "replay.predictor_weights=learned")
    saved = torch.load(tmp_path / "b" / "out" / "cril" / "checkpoints" / "stage2.pt", weights_only=False)
    policies, predictors = saved["parts"]["strategy"]["learned"], saved["parts"]["strategy"]["learned_predictor"]
    # task 0's weights, copied when the second stage moved the models on; task 1's are the live models' (the last
    # stage trains the policy after its replay is made and refits no predictor), so they are never copied
    assert set(policies) == {0} and set(predictors) == {0}
    kept = sum(t.numel() * t.element_size() for w in (policies[0], predictors[0]) for t in w.values())
    assert learned["memory"]["policy_bytes"] > 0 and kept > learned["memory"]["policy_bytes"]
    assert learned["memory_bytes"] - previous["memory_bytes"] == kept
    # the second stage's replay of task 0 is imagined by the same models either way
    assert learned["replay_stats"][1]["replay_actions"] == previous["replay_stats"][1]["replay_actions"]


def test_an_unknown_labeller_is_refused_before_any_work(tmp_path):
    from crilx.config import ConfigError
    from crilx.validate import validate

    with pytest.raises(ConfigError, match="replay.labeller=oldest is unknown; allowed: previous, learned"):
        validate(tiny_config(tmp_path, "cril", "replay.labeller=oldest"))


def test_the_learned_predictor_draws_a_task_with_the_weights_it_had_after_that_task_s_stage(tmp_path):
    from crilx.replay.cril import CRIL

    cfg = tiny_config(tmp_path, "cril", "replay.predictor_weights=learned")
    cril = CRIL(cfg, 2, torch.device("cpu"), 0, 1.0, predictor_weights="learned")
    then = {k: v.clone() for k, v in cril.predictor.net.state_dict().items()}
    cril.learned_predictor[0] = then
    with torch.no_grad():  # a later stage's fit moves the current predictor on
        for w in cril.predictor.net.parameters():
            w.add_(1.0)
    kept = cril._predictor(0)
    assert kept is not cril.predictor
    for k, v in kept.net.state_dict().items():
        assert torch.equal(v, then[k])  # the kept weights
    for (k, now), (_, was) in zip(cril.predictor.net.named_parameters(), kept.net.named_parameters(), strict=True):
        assert not torch.equal(now, was), k  # the current predictor is left as it is
    x = torch.zeros((2, 3, 64, 64))
    a, t = torch.zeros(2, dtype=torch.long), torch.zeros(2, dtype=torch.long)
    moved = torch.zeros(2, 3)
    assert not torch.allclose(kept.step(x, a, t, x, moved), cril.predictor.step(x, a, t, x, moved))
    cril.predictor_weights = "previous"  # the paper's: the current predictor itself
    assert cril._predictor(0) is cril.predictor
    with pytest.raises(ValueError, match="replay.predictor_weights=oldest is unknown; allowed: previous, learned"):
        CRIL(cfg, 2, torch.device("cpu"), 0, 1.0, predictor_weights="oldest")


def test_budget_predictor_weights_sets_the_replay_s_predictor_weights(tmp_path):
    from crilx.config import ConfigError
    from crilx.run import config_digest
    from crilx.validate import validate

    paper = tiny_config(tmp_path, "cril")
    assert (paper.replay.labeller, paper.replay.predictor_weights) == ("previous", "previous")
    kept = tiny_config(tmp_path, "cril", "budget.predictor_weights=learned")
    assert (kept.replay.labeller, kept.replay.predictor_weights) == ("previous", "learned")
    assert config_digest(kept) != config_digest(paper)
    with pytest.raises(ConfigError, match="budget.predictor_weights=oldest is unknown; allowed: previous, learned"):
        validate(tiny_config(tmp_path, "cril", "budget.predictor_weights=oldest"))


def test_an_unknown_predictor_weights_is_refused_before_any_work(tmp_path):
    from crilx.config import ConfigError
    from crilx.validate import validate

    with pytest.raises(ConfigError, match="replay.predictor_weights=oldest is unknown; allowed: previous, learned"):
        validate(tiny_config(tmp_path, "cril", "replay.predictor_weights=oldest"))


def test_a_cril_run_with_the_leg_cap_keeps_each_task_s_runs_and_replays_no_longer_leg(tmp_path):
    plain = run_tiny(tmp_path / "a", "cril")
    capped = run_tiny(tmp_path / "b", "cril", "budget.imagine_leg_cap=true")
    assert capped["config"]["replay"]["leg_cap"] is True and plain["config"]["replay"]["leg_cap"] is False
    assert plain["config_digest"] != capped["config_digest"]
    saved = torch.load(tmp_path / "b" / "out" / "cril" / "checkpoints" / "stage1.pt", weights_only=False)
    runs = saved["parts"]["strategy"]["runs"]
    assert set(runs) == {0} and len(runs[0]) == 7 and runs[0][STOP] == 1  # one stop an episode, at its end
    # the same imagined trajectories (stage 0 is the same), ended earlier where a leg ran too long
    assert capped["replay_stats"][1]["replay_episodes"] == plain["replay_stats"][1]["replay_episodes"]
    assert capped["replay_stats"][1]["replay_frames"] < plain["replay_stats"][1]["replay_frames"]


def test_the_predictor_learns_from_what_predictor_data_names(tmp_path, monkeypatch):
    from types import SimpleNamespace

    from crilx.replay.cril import CRIL
    from crilx.train.fit_cache import FitCache
    from crilx.trajectories import Trajectories

    rng = np.random.default_rng(0)

    def episodes(n, length):
        return [(rng.integers(0, 255, (length, 64, 64, 3), dtype=np.uint8), np.r_[np.ones(length - 1), STOP])
                for _ in range(n)]

    real = Trajectories.from_episodes(episodes(2, 4), 1)
    mixed = Trajectories.concat([real, Trajectories.from_episodes(episodes(3, 5), 0, replayed=True)])
    cfg = tiny_config(tmp_path, "cril")
    seen = {}
    for rule in ("mixed", "real", "early"):
        cril = CRIL(cfg, 3, torch.device("cpu"), 0, 1.0, predictor_data=rule, predictor_depth=3)
        done = {"updates": 0, "samples": 0}

        def fit(data, *args, rule=rule, done=done, **kwargs):
            seen[rule] = data
            return done

        monkeypatch.setattr(cril.generator, "fit", lambda *a, done=done, **k: done)
        monkeypatch.setattr(cril.predictor, "fit", fit)
        ctx = SimpleNamespace(tasks=[1], last=False, held=2, fits=FitCache(None), heldout=None, progress=False,
                              log=lambda *a: None)
        cril.after_task(ctx, real, mixed)
    assert seen["mixed"] is mixed  # the paper's: the imagined replay of task 0 too
    assert seen["real"] is real and not seen["real"].replayed  # the new task's own demonstrations only
    early = seen["early"]  # the real episodes whole, each imagined one's first 3 frames
    assert early.lengths.tolist() == [4, 4, 3, 3, 3] and early.task.tolist() == [1, 1, 0, 0, 0]
    imagined = mixed.of_task(0)
    for i in range(3):
        np.testing.assert_array_equal(early.episode(2 + i)[0], imagined.episode(i)[0][:3])
        np.testing.assert_array_equal(early.episode(2 + i)[1], imagined.episode(i)[1][:3])
    with pytest.raises(ValueError, match="replay.predictor_data=imagined is unknown; allowed: mixed, real"):
        CRIL(cfg, 3, torch.device("cpu"), 0, 1.0, predictor_data="imagined")
    with pytest.raises(ValueError, match="replay.predictor_depth=1 is invalid"):
        CRIL(cfg, 3, torch.device("cpu"), 0, 1.0, predictor_data="early", predictor_depth=1)


def test_an_unknown_predictor_data_is_refused_before_any_work(tmp_path):
    from crilx.config import ConfigError
    from crilx.validate import validate

    with pytest.raises(ConfigError, match="replay.predictor_data=imagined is unknown; allowed: mixed, real"):
        validate(tiny_config(tmp_path, "cril", "replay.predictor_data=imagined"))
    with pytest.raises(ConfigError, match="replay.predictor_depth=1 is invalid; allowed: a whole number >= 2"):
        validate(tiny_config(tmp_path, "cril", "replay.predictor_depth=1"))
