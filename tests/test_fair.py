"""The fairness rules: equal policy updates for the offline model, equal generator budgets and replayed frames,
success that can be read (episode end reasons, intervals) and no Omega divided by a figure near zero."""

from __future__ import annotations

import math

import pytest

from conftest import run_tiny
from crilx import metrics
from crilx.report.intervals import ratio_interval, wilson

FAST = ["eval.episodes=2", "eval.final_episodes=3"]


def test_wilson_interval_matches_known_values():
    lo, hi = wilson(15, 30)
    assert lo == pytest.approx(0.3315, abs=1e-3) and hi == pytest.approx(0.6685, abs=1e-3)
    lo, hi = wilson(0, 30)
    assert lo == 0.0 and hi == pytest.approx(0.1135, abs=1e-3)
    assert wilson(30, 30)[1] == 1.0 and wilson(0, 0) is None


def test_ratio_is_refused_over_a_figure_near_zero():
    assert ratio_interval([0.1, 0.2], [0.02, 0.05]) is None
    r, lo, hi = ratio_interval([0.4, 0.5, 0.6], [0.8, 0.9, 1.0])
    assert r == pytest.approx(0.5 / 0.9) and lo <= r <= hi


def test_no_omega_divides_by_an_ideal_near_zero():
    R = [[0.1], [0.2, 0.9], [0.1, 0.8, 0.9]]
    assert metrics.omega_all(R, [0.033, 1.0, 1.0], metrics.MIN_IDEAL) is None
    assert metrics.omega_base(R, [0.033, 1.0, 1.0], metrics.MIN_IDEAL) is None
    assert metrics.omega_all(R, [0.033, 1.0, 1.0]) > 1.5  # what the unguarded definition would print
    assert metrics.omega_base(R, [0.5, 1.0, 1.0], metrics.MIN_IDEAL) == pytest.approx(0.3)


def test_offline_model_makes_as_many_policy_updates_as_a_sequential_method(tmp_path):
    joint = run_tiny(tmp_path / "j", "joint", *FAST)
    finetune = run_tiny(tmp_path / "f", "finetune", *FAST)
    tasks = len(finetune["tasks"])
    steps = finetune["config"]["train"]["steps"]
    assert joint["spent"]["policy_updates"] == finetune["spent"]["policy_updates"] == tasks * steps
    assert joint["curve"][-1]["step"] == tasks * steps


def test_generative_methods_get_equal_budgets_and_replay_equal_frames(tmp_path):
    # 26 frames a step = 2 clips of 13 for MoCoGAN, so the measured spend can match exactly
    # 4 critic steps at n_critic 2: two generator updates for every GAN
    runs = {m: run_tiny(tmp_path / m, m, *FAST, "budget.generator_batch=26", "budget.generator_steps=4",
                        "generator.n_critic=2") for m in ("cril", "dgr", "tdgr")}
    gen = {m: r["spent"]["models"]["generator"] for m, r in runs.items()}
    steps = runs["cril"]["config"]["budget"]["generator_steps"]
    assert all(g["updates"] == steps and g["samples"] == steps * 26 for g in gen.values()), gen  # one stage fits
    assert all(g["generator_updates"] == steps // 2 for g in gen.values()), gen  # recorded beside the critic's
    assert runs["cril"]["spent"]["models"]["predictor"]["updates"] > 0
    # dgr replays, per earlier task, new demonstrations x that task's mean demonstration length
    cfg = runs["dgr"]["config"]
    stage = runs["dgr"]["spent"]["stages"][1]
    assert list(stage["replay_episodes_per_task"]) == ["0"]
    assert stage["replay_frames_per_task"]["0"] > cfg["data"]["train_episodes"]  # more than one per demonstration
    tdgr = runs["tdgr"]["spent"]["stages"][1]
    assert tdgr["replay_episodes_per_task"]["0"] == cfg["data"]["train_episodes"]
    ratio = stage["replay_frames_per_task"]["0"] / tdgr["replay_frames_per_task"]["0"]
    assert 0.5 < ratio < 2.0, (stage, tdgr)


def test_replay_steps_per_task_grow_with_the_tasks_held_and_are_recorded(tmp_path):
    """budget.replay_steps_per=task: the fit after task k makes k x the steps, for the generator and the predictor
    alike, and every stage's record says what it spent; the default keeps one figure a stage."""
    three = ["task_sequence.limit=3", "budget.generator_steps=2", "budget.predictor_steps=2"]
    grown = run_tiny(tmp_path / "task", "cril", *FAST, *three, "budget.replay_steps_per=task")
    fixed = run_tiny(tmp_path / "stage", "cril", *FAST, *three)
    for out, want in ((grown, [2, 4]), (fixed, [2, 2])):
        stages = out["spent"]["stages"]
        for part in ("generator", "predictor"):
            assert [st["models"][part]["updates"] for st in stages[:2]] == want, (part, stages)
        assert "generator" not in stages[2]["models"]  # nothing is fitted after the last task
    assert grown["spent"]["models"]["generator"]["updates"] == 6
    assert grown["config"]["budget"]["replay_steps_per"] == "task"


def test_a_video_generator_that_scores_fewer_frames_is_seen_to_spend_less(tmp_path):
    """spent is measured, not copied from the config: at 8 frames a step and clips of 13, MoCoGAN scores one
    clip (13 frames) a step, and results.json says so."""
    out = run_tiny(tmp_path, "tdgr", *FAST, "budget.generator_batch=8")
    g = out["spent"]["models"]["generator"]
    assert g["samples"] == g["updates"] * 13


def test_paper_dgr_setting_replays_ten_images_per_demonstration(tmp_path):
    out = run_tiny(tmp_path, "dgr", *FAST, "replay.sample_factor=10")
    n = out["config"]["data"]["train_episodes"]
    assert out["spent"]["stages"][1]["replay_frames_per_task"]["0"] == 10 * n


def test_every_episode_records_why_it_ended(tmp_path):
    out = run_tiny(tmp_path, "finetune", *FAST)
    counts = [len(st["episodes"]["0"]["end"]) for st in out["rollouts"]]
    assert counts == [2, 3]  # intermediate stage, then the final one
    for st, row in zip(out["rollouts"], out["success"], strict=True):
        for task, ep in st["episodes"].items():
            assert set(ep["end"]) <= {"success", "stop", "cap"}
            assert len(ep["length"]) == len(ep["end"]) and min(ep["length"]) >= 1
            share = sum(e == "success" for e in ep["end"]) / len(ep["end"])
            assert math.isclose(share, row[int(task)])


def test_memory_after_each_task_and_evaluation_time_are_recorded(tmp_path):
    out = run_tiny(tmp_path, "rehearsal", *FAST)
    memory = [st["memory_bytes"] for st in out["spent"]["stages"]]
    assert 0 < memory[0] < memory[1] == out["memory_bytes"]  # rehearsal's buffer grows with the tasks
    assert out["timings"]["eval_curve"] > 0 and out["timings"]["policy_train"] > 0


def test_where_the_data_is_cached_does_not_change_a_runs_identity(tmp_path):
    from conftest import tiny_config
    from crilx.run import config_digest

    a = tiny_config(tmp_path / "a", "cril")
    b = tiny_config(tmp_path / "b", "cril")
    assert a.data.root != b.data.root and config_digest(a) == config_digest(b)
    assert config_digest(tiny_config(tmp_path / "a", "cril", "seed=1")) != config_digest(a)


def test_a_setting_added_later_leaves_a_runs_identity_alone_at_its_neutral_value(tmp_path):
    """A sweep started before a setting existed resumes under the code that added it: at the value that does what
    the code did before, the setting is not part of the digest; at any other value it is."""
    from omegaconf import OmegaConf, open_dict

    from conftest import tiny_config
    from crilx.run import NEUTRAL_SETTINGS, config_digest

    cfg = tiny_config(tmp_path, "cril")
    older = OmegaConf.create(OmegaConf.to_container(cfg, resolve=True))  # settings read through others' keys too
    with open_dict(older):
        for key in NEUTRAL_SETTINGS:
            group, _, name = key.rpartition(".")
            assert OmegaConf.select(older, key) == NEUTRAL_SETTINGS[key]  # the defaults are the neutral values
            del OmegaConf.select(older, group)[name]
    assert config_digest(older) == config_digest(cfg)
    for change in ("predictor.from_first=true", "predictor.motion_weight=1.0", "data.env.object_marker=true",
                   "data.env.grip=task",
                   "budget.soft_labels=true", "budget.predictor_skips=true", "predictor.weight_average=0.99",
                   "predictor.net_move=true"):
        assert config_digest(tiny_config(tmp_path, "cril", change)) != config_digest(cfg), change
    anchored = tiny_config(tmp_path, "cril", "budget.predictor_anchor=true")
    taught = tiny_config(tmp_path, "cril", "budget.predictor_anchor=true", "predictor.anchor_mask_weight=1.0")
    assert config_digest(taught) != config_digest(anchored)
    joint = tiny_config(tmp_path, "joint")
    assert config_digest(tiny_config(tmp_path, "joint", "train.offline_mix=sequential")) != config_digest(joint)


def test_a_setting_only_the_offline_model_reads_leaves_a_continual_runs_identity_alone(tmp_path):
    """A preset may pick the offline model's task mix without changing the digest of the continual runs it
    recorded before: they never read it."""
    from conftest import tiny_config
    from crilx.run import config_digest

    for method in ("cril", "rehearsal", "finetune"):
        cfg = tiny_config(tmp_path, method)
        assert config_digest(tiny_config(tmp_path, method, "train.offline_mix=sequential")) == config_digest(cfg)
    one = tiny_config(tmp_path, "joint", "task_sequence.limit=1")  # one task: nothing to mix
    assert config_digest(tiny_config(tmp_path, "joint", "task_sequence.limit=1", "train.offline_mix=sequential")) \
        == config_digest(one)


def test_rollouts_after_the_last_task_only_keep_one_row_of_s_per_stage(tmp_path):
    out = run_tiny(tmp_path, "finetune", "eval.episodes=0", "eval.final_episodes=2")
    assert len(out["success"]) == len(out["accuracy"]) == 2
    assert out["success"][0] == [None, None] and all(v is not None for v in out["success"][1])


def test_a_figure_that_only_some_stages_record_gets_no_total():
    """A run resumed across the version that added `generator_updates` has it for its later stages only: a sum
    over those would pass for the run's whole spend, so the total leaves it out and keeps the per-stage figures."""
    from crilx.run import _spent_totals

    old = {"updates": 5, "samples": 40, "seconds": 1.0}
    stages = [{"models": {"generator": old}, "replay_frames_per_task": {}, "policy_updates": 1, "policy_samples": 8},
              {"models": {"generator": {**old, "generator_updates": 1}}, "replay_frames_per_task": {},
               "policy_updates": 1, "policy_samples": 8}]
    got = _spent_totals(stages, 3.0)["models"]["generator"]
    assert got == {"updates": 10, "samples": 80, "seconds": 2.0}
    both = _spent_totals([stages[1], stages[1]], 3.0)["models"]["generator"]
    assert both["generator_updates"] == 2
