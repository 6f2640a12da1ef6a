"""Imitation that can succeed: the closed-loop stop rule, the policy budget in epochs, the registered policy
encoders and the single-task ceiling table."""

from __future__ import annotations

import json
import math

import pytest
import torch

from conftest import run_tiny, tiny_config
from crilx.config import ConfigError
from crilx.continual import Budget, Stage
from crilx.eval.success import closed_loop_action
from crilx.models.policy import POLICIES
from crilx.report import ceiling
from crilx.report.collect import load_run
from crilx.sim.actions import STOP
from crilx.train.policy_trainer import BalancedSampler
from crilx.validate import validate


def _logits(p):
    return torch.log(torch.tensor(p))


def test_a_stop_below_the_threshold_becomes_the_likeliest_move():
    p = [0.45, 0.05, 0.05, 0.30, 0.05, 0.05, 0.05]
    assert closed_loop_action(_logits(p), None) == STOP  # plain argmax stops
    assert closed_loop_action(_logits(p), 0.5) == 3  # +y, the likeliest move
    assert closed_loop_action(_logits([0.6, 0.1, 0.1, 0.05, 0.05, 0.05, 0.05]), 0.5) == STOP
    assert closed_loop_action(_logits([0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.7]), 0.5) == 6


def test_a_higher_stop_threshold_makes_the_same_move_wherever_a_lower_one_did_not_stop():
    """Why success can only rise with the threshold, episode by episode: Meta-World ends an episode at success
    before the policy acts, so a successful episode never stopped; on each of its frames a higher threshold makes
    the same move, the simulator is deterministic, and the episode replays to the same success."""
    g = torch.Generator().manual_seed(0)
    thresholds = [0.5, 0.9, 0.99, 1.01]
    held = 0
    for _ in range(500):
        logits = torch.randn(7, generator=g) * 3
        moves = [closed_loop_action(logits, t) for t in thresholds]
        for low, high in zip(moves, moves[1:]):
            if low != STOP:
                assert high == low
                held += 1
    assert held > 500  # the property was checked, not skipped
    assert closed_loop_action(_logits([0.95, 0.05, 0, 0, 0, 0, 0]), 0.99) == 1  # and 0.99 overrides a 0.95 stop


def test_epochs_give_every_method_the_same_updates_per_task_and_joint_their_sum():
    b = Budget(steps=None, epochs=10, batch_size=32, curve_every=50)
    frames = {0: 1000, 1: 333, 2: 64}
    per_task = [b.stage_steps(Stage(i, [i], [i]), frames) for i in range(3)]
    assert per_task == [math.ceil(10 * 1000 / 32), math.ceil(10 * 333 / 32), 20]
    assert b.stage_steps(Stage(0, [0, 1, 2], [0, 1, 2]), frames) == sum(per_task)
    assert Budget(steps=7, epochs=None, batch_size=32, curve_every=5).stage_steps(Stage(0, [0, 1], [0, 1]), frames) == 14


def _draws(frame_task: list[int], n: int, shares=None, seed: int = 0) -> torch.Tensor:
    ft = torch.tensor(frame_task)
    idx = BalancedSampler(ft, torch.Generator().manual_seed(seed), shares).sample(n)
    return torch.bincount(ft[idx], minlength=3)


def test_the_sequential_offline_mix_draws_each_task_as_often_as_a_sequential_run():
    """A sequential run with balanced replay, counted by sampling it stage by stage, against one offline stage of
    the same total updates under offline_mix=sequential; the balanced mix gives every task a third instead."""
    frames = {0: 1144, 1: 1000, 2: 1192}  # reach, button-press, drawer-open at the quick preset
    b = Budget(steps=None, epochs=30, batch_size=32, curve_every=100, offline_mix="sequential")
    tasks = [j for j, f in frames.items() for _ in range(f)]
    staged = sum(_draws([j for j in tasks if j <= k], 32 * b.task_steps(frames[k]), seed=k) for k in frames)
    offline = Stage(0, [0, 1, 2], [0, 1, 2])
    total = 32 * b.stage_steps(offline, frames)
    assert int(staged.sum()) == total
    mixed = _draws(tasks, total, b.task_shares(offline, frames), seed=7)
    assert torch.allclose(mixed.double() / total, staged.double() / total, atol=0.01)
    assert staged[0] / total > 0.55 and staged[2] / total < 0.15  # far from a third each
    balanced = Budget(None, 30, 32, 100).task_shares(offline, frames)
    assert balanced is None and torch.allclose(_draws(tasks, total).double() / total, torch.full((3,), 1 / 3).double(),
                                               atol=0.01)
    assert b.task_shares(Stage(1, [1], [0, 1]), frames) is None  # a sequential stage stays balanced


def test_task_shares_must_name_the_tasks_the_data_holds():
    with pytest.raises(ValueError, match=r"task shares for tasks \[0, 1\], but the data holds tasks \[0, 1, 2\]"):
        _draws([0, 1, 2], 8, {0: 0.5, 1: 0.5})


def test_a_joint_run_records_its_task_shares(tmp_path):
    out = run_tiny(tmp_path, "joint", "train.offline_mix=sequential", "eval.episodes=0", "eval.final_episodes=0")
    (stage,) = out["spent"]["stages"]
    shares = {int(k): v for k, v in stage["policy_task_shares"].items()}
    assert sorted(shares) == [0, 1] and shares[0] > shares[1] and abs(sum(shares.values()) - 1) < 1e-4


def test_a_run_in_epochs_records_the_updates_and_epochs_it_made(tmp_path):
    out = run_tiny(tmp_path, "finetune", "train.steps=null", "train.epochs=2", "eval.episodes=0",
                   "eval.final_episodes=0")
    for stage, demo in zip(out["spent"]["stages"], out["demonstrations"].values()):
        frames = demo["length_mean"] * demo["episodes"]
        assert stage["policy_updates"] == math.ceil(2 * frames / out["config"]["train"]["batch_size"])
        batch = out["config"]["train"]["batch_size"]
        assert 2 <= stage["policy_epochs"] < 2 + batch / frames  # ceil: at most one batch over


@pytest.mark.parametrize("extra, message", [
    (["train.epochs=5"], "exactly one set"),
    (["train.steps=null"], "exactly one set"),
    (["train.steps=null", "train.epochs=-1"], "train.epochs=-1.0 is invalid"),
    (["eval.stop_threshold=1.5"], "eval.stop_threshold=1.5 is invalid"),
])
def test_bad_budget_or_stop_rule_is_refused(tmp_path, extra, message):
    cfg = tiny_config(tmp_path, "finetune", *extra)
    with pytest.raises(ConfigError, match=message.replace("(", r"\(")):
        validate(cfg)


@pytest.mark.parametrize("name, updates", [("cnn", 150), ("coordconv", 300), ("keypoints", 150)])
def test_every_policy_encoder_learns_where_a_dot_is(name, updates):
    """The tasks' decisions hinge on positions: each encoder must tell a dot left of centre from one right of it.
    coordconv gets 300 updates: at 150 it sat at chance (loss ln 2) on three of eight seeds, which of them depending
    on the arithmetic, and at 300 all eight tell the sides apart; cnn and keypoints are at 1.00 on five seeds at 150
    (AMD EPYC with AVX-512)."""
    torch.manual_seed(0)
    policy = POLICIES.build(name)
    opt = torch.optim.Adam(policy.parameters(), lr=2e-3)

    def batch(n=32):
        x = torch.full((n, 3, 64, 64), -1.0)
        col = torch.randint(8, 56, (n,))
        for i, c in enumerate(col.tolist()):
            x[i, 0, 30:33, c:c + 3] = 1.0
        return x, (col >= 32).long() + 1  # class 1 left of centre, class 2 right of it
    for _ in range(updates):
        x, y = batch()
        loss = torch.nn.functional.cross_entropy(policy(x), y)
        opt.zero_grad()
        loss.backward()
        opt.step()
    x, y = batch(200)
    assert (policy(x).argmax(1) == y).float().mean() > 0.9


def _results(task, demos, ends, seed=0, tasks=None):
    return {"method": "joint", "tasks": tasks or [task], "seed": seed, "status": "complete", "offline": True,
            "config": {"data": {"train_episodes": demos}}, "accuracy": [[0.9]], "expert_success": [1.0],
            "rollouts": [{"stage": 0, "episodes": {"0": {"end": ends, "length": [40] * len(ends)}}}],
            "demonstrations": {"0": {"length_mean": 45.0, "length_min": 30, "length_max": 60, "episodes": demos}},
            "spent": {"stages": [{"policy_epochs": 50.0, "policy_seconds": 12.0}]}}


def _write(root, name, results):
    path = root / name / "results.json"
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps(results))
    return path


def test_ceiling_table_reads_success_intervals_and_end_reasons(tmp_path):
    _write(tmp_path, "r20", _results("reach-v3", 20, ["success"] * 27 + ["stop", "cap", "cap"]))
    _write(tmp_path, "r100", _results("reach-v3", 100, ["success"] * 30))
    _write(tmp_path, "d20", _results("drawer-open-v3", 20, ["success"] * 15 + ["stop"] * 15))
    _write(tmp_path, "not_a_ceiling_run", _results("reach-v3", 20, [], tasks=["a", "b"]))
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "results.json").write_text("{")
    cells = ceiling.collect(tmp_path)
    text = ceiling.table(iter(cells), ["reach-v3", "drawer-open-v3"])  # any iterable will do
    reach, drawer = text.splitlines()[2], text.splitlines()[3]
    assert "0.90 [0.74, 0.97]" in reach and "27/1/2" in reach and "1.00 [0.89, 1.00]" in reach
    assert "45.0 [30, 60]" in reach and "(paper: 23 to 124)" in text
    assert "0.50 [0.33, 0.67]" in drawer and "15/15/0" in drawer
    assert len(cells) == 3
    twice = ceiling.table(cells, ceiling.paper_order(["drawer-open-v3", "my-task", "reach-v3", "drawer-open-v3"]))
    assert [line.split(" | ")[0] for line in twice.splitlines()[2:]] == ["| reach-v3", "| drawer-open-v3"]
    assert ceiling.paper_order(["my-task", "drawer-open-v3", "reach-v3"]) == ["reach-v3", "drawer-open-v3", "my-task"]
    assert "seeds" not in text  # one seed a cell: the table as it always was
    with pytest.raises(ValueError, match="one task"):
        ceiling.cell_of(load_run(tmp_path / "not_a_ceiling_run" / "results.json"))


def test_ceiling_table_pools_every_seed_of_a_cell(tmp_path):
    """Seeds of one task spread by 0.1-0.3 at 20 demonstrations: a cell pools their episodes, not the first seed's."""
    second = _results("reach-v3", 20, ["success"] * 12 + ["cap"] * 18, seed=1)
    second["accuracy"] = [[0.7]]
    _write(tmp_path, "s0", _results("reach-v3", 20, ["success"] * 27 + ["stop", "cap", "cap"]))
    _write(tmp_path, "s1", second)
    _write(tmp_path, "d0", _results("drawer-open-v3", 20, ["success"] * 30))
    text = ceiling.table(ceiling.collect(tmp_path), ["reach-v3", "drawer-open-v3"])
    assert "20: seeds" in text.splitlines()[0]
    reach, drawer = text.splitlines()[2], text.splitlines()[3]
    # 39 of 60 episodes, Wilson interval of the pooled count; accuracy the seeds' mean; ends summed
    assert "| 0.800 | 0.65 [0.52, 0.76] | 39/1/20 | 0,1 |" in reach
    assert drawer.endswith("| 30/0/0 | 0 |")


def test_ceiling_cli_trains_each_task_alone_records_and_resumes(tmp_path, capsys):
    from conftest import TINY
    from crilx.cli.ceiling import main

    # overrides on either side of the options, as a user types them
    args = [*TINY, "--demos", "3", "--table", str(tmp_path / "table"), "task_sequence.limit=2",
            f"out_root={tmp_path / 'out'}", f"data.root={tmp_path / 'data'}", "eval.final_episodes=2"]
    readme = tmp_path / "table" / "README.md"
    readme.parent.mkdir()
    readme.write_text("# prose\n<!-- results:ceiling -->\nstale\n<!-- /results:ceiling -->\nmore prose\n")
    assert main(args) == 0
    runs = sorted((tmp_path / "table" / "runs").glob("*/demos=3/seed=0/results.json"))
    assert [p.parts[-4] for p in runs] == ["synth-green", "synth-red"]
    table = (tmp_path / "table" / "ceiling.md").read_text()
    assert "synth-red" in table and "synth-green" in table and "3 demos: accuracy" in table
    # the README's block holds the table as written, its prose around it kept
    assert readme.read_text() == (f"# prose\n<!-- results:ceiling -->\n{table.strip()}\n"
                                  "<!-- /results:ceiling -->\nmore prose\n")
    trained = sorted((tmp_path / "out" / "ceiling").glob("*/demos=3/seed=0/results.json"))
    before = [(p.stat().st_mtime_ns, p.read_bytes()) for p in [*trained, *runs]]
    assert main(args) == 0  # a rerun finds both runs finished: nothing is trained or recorded again
    assert [(p.stat().st_mtime_ns, p.read_bytes()) for p in [*trained, *runs]] == before
    capsys.readouterr()
    assert main([*args, "train.lr=0.002"]) == 2  # another config into the same runs: one line, nothing overwritten
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "holds a run with another config" in err, err
    assert [(p.stat().st_mtime_ns, p.read_bytes()) for p in [*trained, *runs]] == before
    assert main(["--demos", "0", *TINY]) == 2
    assert "--demos 0 is invalid" in capsys.readouterr().err


def test_bf16_is_refused_where_the_machine_has_no_native_bf16(tmp_path, monkeypatch):
    import crilx.train.policy_trainer as trainer

    monkeypatch.setattr(trainer, "native_bf16", lambda device="cpu": False)
    with pytest.raises(ConfigError, match="train.bf16=true is invalid here"):
        validate(tiny_config(tmp_path, "finetune", "train.bf16=true"))
    monkeypatch.setattr(trainer, "native_bf16", lambda device="cpu": True)
    validate(tiny_config(tmp_path, "finetune", "train.bf16=true", "train.channels_last=true"))


def test_random_shift_moves_the_picture_and_keeps_its_shape():
    from crilx.train.augment import random_shift

    x = torch.full((64, 3, 16, 16), -1.0)
    x[:, :, 8, 8] = 1.0  # one bright pixel in the middle
    y = random_shift(x, 2, torch.Generator().manual_seed(0))
    assert y.shape == x.shape and y.min() >= -1 and y.max() <= 1
    where = [tuple((img[0] == 1).nonzero()[0].tolist()) for img in y]
    assert all(abs(r - 8) <= 2 and abs(c - 8) <= 2 for r, c in where)
    assert len(set(where)) > 10  # each image gets its own shift


def test_blur_touches_only_the_images_drawn_for_it_and_blurs_each_as_if_alone():
    from crilx.train.augment import _uniform, gaussian_blur

    x = torch.rand(16, 3, 64, 64, generator=torch.Generator().manual_seed(1)) * 2 - 1
    y = gaussian_blur(x, 0.5, (0.5, 1.0), torch.Generator().manual_seed(0))
    changed = [not torch.equal(a, b) for a, b in zip(x, y)]
    assert 0 < sum(changed) < len(x)  # some images drawn, some not; the undrawn ones kept to the bit
    for i in [i for i, c in enumerate(changed) if c]:
        g = torch.Generator().manual_seed(0)  # replay the draws: this image's sigma, with p=1 it alone is blurred
        sigma = _uniform(16, 0.5, 1.0, g, x.device)[i].item()
        alone = gaussian_blur(x[i : i + 1], 1.0, (sigma, sigma), torch.Generator())
        assert torch.equal(alone[0], y[i])  # each image's channels are their own groups of the depthwise conv
        assert y[i].std() < x[i].std()  # smoother


def test_augment_keeps_the_layout_the_policy_has_always_read():
    """The policy's convs pick their kernel by the input's memory layout, so a layout change is a change of bits:
    the frames come channels-last from `uint8_to_float`, and each step returns the layout it always did."""
    from crilx.frames import uint8_to_float
    from crilx.train.augment import AugmentConfig, augment

    x = uint8_to_float(torch.randint(0, 255, (8, 64, 64, 3), dtype=torch.uint8))
    assert x.is_contiguous(memory_format=torch.channels_last)
    plain = {"erasing_p": 0.0, "jitter": 0.0, "noise_std": 0.0, "blur_p": 0.0}
    cases = {
        "the paper's": ({}, "contiguous"),  # random erasing last: a fresh tensor
        "jitter and noise": ({**plain, "jitter": 0.05, "noise_std": 0.02}, "channels_last"),  # x's own layout
        "blur drawn for none": ({**plain, "blur_p": 1e-9}, "contiguous"),
        "blur drawn for all": ({**plain, "blur_p": 1.0}, "contiguous"),
    }
    for name, (cfg, layout) in cases.items():
        y = augment(x, AugmentConfig(**cfg), torch.Generator().manual_seed(0))
        fmt = torch.contiguous_format if layout == "contiguous" else torch.channels_last
        assert y.is_contiguous(memory_format=fmt), name
