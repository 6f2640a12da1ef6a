"""Bad input: one line naming the field and what is allowed, a non-zero exit, and no results left behind."""

from __future__ import annotations

import sys

import pytest

from crilx.cli import train as train_cli

BAD = [
    # (command-line overrides, text the one-line error must contain)
    ([], "no method chosen"),
    (["+method=nope"], "Available options in 'method'"),
    (["+method=cril", "+method=dgr"], "Multiple values for method"),
    (["+method=cril", "task_sequence.tasks=[reach-v3,nope-v3]"], "unknown task 'nope-v3'; known:"),
    (["+method=cril", "preset=huge"], "Available options in 'preset'"),
    (["+method=cril", "data.train_episodes=0"], "data.train_episodes=0 is invalid"),
    (["+method=cril", "data.train_episodes=-4"], "data.train_episodes=-4 is invalid"),
    (["+method=cril", "data.train_episodes=3", "data.heldout_episodes=5"], "data.heldout_episodes=5 is more than"),
    (["+method=cril", "data.heldout_episodes=0"], "data.heldout_episodes=0 is invalid"),
    (["+method=cril", "seed=abc"], "could not be converted to Integer"),
    (["+method=cril", "train.lr=-0.1"], "train.lr=-0.1 is invalid"),
    (["+method=cril", "train.steps=0"], "train.steps=0 is invalid"),
    (["+method=cril", "train.batch_size=-1"], "train.batch_size=-1 is invalid"),
    (["+method=cril", "device=tpu"], "device=tpu is invalid; allowed: auto, cpu, cuda"),
    (["+method=cril", "out_root=/proc/crilx-out"], "out_root=/proc/crilx-out is not writable"),
    (["+method=cril", "fit_cache=/proc/crilx-fits"], "fit_cache=/proc/crilx-fits is not writable"),
    (["+method=cril", "generator=diffusion"], "Available options in 'generator'"),
    (["+method=cril", "logger=tensorboard"], "Available options in 'logger'"),
    (["+method=cril", "logger.mode=sometimes"], "logger.mode=sometimes is invalid"),
    (["+method=cril", "eval.episodes=-2"], "eval.episodes=-2 is invalid"),
    (["+method=cril", "task_sequence.limit=0"], "task_sequence.limit=0 is invalid"),
    (["+method=cril", "budget.generator_steps=-5"], "budget.generator_steps=-5 is invalid"),
    (["+method=cril", "data.dart_noise=1.5"], "data.dart_noise=1.5 is invalid; allowed: a probability in [0, 1)"),
    (["+method=cril", "data.env.grip=closed"], "data.env.grip=closed is unknown; allowed: open, task"),
    (["+method=cril", "train.weight_average=1.0"],
     "train.weight_average=1.0 is invalid; allowed: a decay in [0, 1) (0: off)"),
    (["+method=cril", "budget.scale=0"], "budget.scale=0.0 is invalid; allowed: a number > 0"),
    (["+method=joint", "train.offline_mix=staged"], "train.offline_mix=staged is unknown; allowed: balanced, sequential"),
    (["+method=cril", "train.lr_schedule=step"], "train.lr_schedule=step is unknown; allowed: constant, cosine"),
    (["+method=cril", "budget.imagine_end=soon"], "budget.imagine_end=soon is unknown; allowed: argmax, peak, peak_move"),
    (["+method=dgr", "generator.batch_std=std"],
     "generator.batch_std=std is unknown for generator=wgangp; allowed: none, mean, features"),
    (["+method=cril", "generator.task_bias_modes=0"], "generator.task_bias_modes=0 is invalid; allowed: 1, or K > 1"),
    (["+method=tdgr", "budget.gan_task_bias_modes=0"], "budget.gan_task_bias_modes=0 is invalid; allowed: 1, or K > 1"),
    (["+method=tdgr", "budget.video_span=strided"], "budget.video_span=strided is unknown; allowed: contiguous, whole"),
    (["+method=tdgr", "budget.video_span=contiguous", "generator.task_bias_phases=true"],  # phases of contiguous clips
     "generator.task_bias_phases=true is invalid here; allowed: with generator.task_bias=true and whole clips"),
    (["+method=cril", "budget.gan_task_bias=false", "budget.gan_task_bias_modes=1", "generator.task_bias_modes=4"],
     "generator.task_bias_modes=4 is invalid; allowed: 1, or K > 1 with generator.task_bias=true"),
    (["+method=dgr", "budget.gan_task_bias=false"],  # the quick preset's four bias images need the bias
     "budget.gan_task_bias_modes=4 is invalid; allowed: 1, or K > 1 with budget.gan_task_bias=true"),
    (["+method=cril", "generator.conditioning=concat"],
     "generator.conditioning=concat is unknown for generator=wgangp; allowed: projection, planes"),
    (["+method=dgr", "budget.replay_steps_per=epoch"], "budget.replay_steps_per=epoch is unknown; allowed: stage, task"),
    (["+method=cril", "predictor.motion_weight=-2"], "predictor.motion_weight=-2.0 is invalid; allowed: a number >= 0"),
    (["+method=cril", "predictor.net_move=true", "predictor.from_first=true"],
     "predictor.net_move=true is invalid with predictor.from_first=true"),
    (["+method=cril", "predictor.anchor_mask_weight=1.0"],
     "predictor.anchor_mask_weight=1.0 is invalid without the anchor; allowed: 0, or a weight > 0 with"),
    (["+method=cril", "predictor.weight_average=1.0"],
     "predictor.weight_average=1.0 is invalid; allowed: a decay in [0, 1) (0: off)"),
    (["+method=cril", "policy.name=resnet"], "unknown policy 'resnet'"),
    (["+method=cril", "data.env.msaa_samples=-1"], "data.env.msaa_samples=-1 is invalid"),
    (["+method=cril", "data.env.settle_steps=-3"], "data.env.settle_steps=-3 is invalid"),
    (["+method=cril", "data.env.frame_size=32"], "data.env.frame_size=32 is invalid; allowed: 64"),
    (["+method=cril", "not_a_key=1"], "Could not override 'not_a_key'"),
    (["+method=finetune,nope", "-m"], "Available options in 'method'"),
    (["+method=cril", "seed=0,x", "-m"], "could not be converted to Integer"),
]


@pytest.mark.parametrize("argv,expected", BAD, ids=[" ".join(a) or "no-method" for a, _ in BAD])
def test_bad_config_fails_in_one_line_before_any_work(argv, expected, tmp_path, monkeypatch, capsys):
    out_root = tmp_path / "out"
    if not any(a.startswith("out_root=") for a in argv):
        argv = [*argv, f"out_root={out_root}"] if argv else argv
    monkeypatch.setattr(sys, "argv", ["crilx", *argv])
    with pytest.raises(SystemExit) as e:
        train_cli.main()
    assert e.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert err.startswith("crilx: error: ") and expected in err, err
    assert not list(tmp_path.rglob("results.json"))


def test_a_cuda_request_without_cuda_is_refused(tmp_path, monkeypatch, capsys):
    import torch

    if torch.cuda.is_available():
        pytest.skip("this machine has CUDA")
    monkeypatch.setattr(sys, "argv", ["crilx", "+method=cril", "device=cuda", f"out_root={tmp_path}"])
    with pytest.raises(SystemExit):
        train_cli.main()
    assert "no CUDA device is available" in capsys.readouterr().err


def test_import_of_a_missing_path_is_one_line(tmp_path, capsys):
    from crilx.cli.data import main as data_main

    code = data_main(["import", str(tmp_path / "nowhere"), "--task", "mine", "--root", str(tmp_path / "store")])
    err = capsys.readouterr().err.strip()
    assert code != 0 and len(err.splitlines()) == 1 and "nowhere" in err
    assert not (tmp_path / "store").exists() or not any((tmp_path / "store").rglob("manifest.json"))
