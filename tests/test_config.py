"""Every method composes with every preset; unknown names fail with a message listing what exists."""

from __future__ import annotations

import pytest
from hydra.errors import HydraException, MissingConfigException
from omegaconf import OmegaConf

from crilx.components import registries
from crilx.config import ConfigError, compose_config, group_options
from crilx.validate import validate

METHODS = group_options("method")
PRESETS = group_options("preset")


def test_the_paper_methods_and_presets_exist():
    assert {"finetune", "rehearsal", "dgr", "tdgr", "cril", "joint"} <= set(METHODS)
    assert {"smoke", "quick", "paper"} <= set(PRESETS)


@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("method", METHODS)
def test_every_method_composes_and_validates_with_every_preset(method, preset, tmp_path):
    cfg = compose_config([f"+method={method}", f"preset={preset}", f"out_root={tmp_path}"])
    assert cfg.method.name == method
    assert cfg.replay.name == method.split("_")[0]
    validate(cfg)


def test_quick_is_the_default_preset_and_cuts_the_sequence():
    from crilx.config import tasks_of

    cfg = compose_config(["+method=finetune"])
    assert cfg.preset.name == "quick"
    assert tasks_of(cfg) == ["reach-v3", "button-press-v3", "drawer-open-v3"]
    assert len(tasks_of(compose_config(["+method=finetune", "preset=paper"]))) == 10


def test_generative_methods_pick_their_components():
    cril = compose_config(["+method=cril"])
    assert (cril.generator.name, cril.predictor.name) == ("wgangp", "encdec")
    assert compose_config(["+method=tdgr"]).generator.name == "mocogan"
    assert compose_config(["+method=dgr"]).predictor is None
    assert compose_config(["+method=cril", "generator=vae"]).generator.name == "vae"


def test_presets_set_budgets_that_components_read():
    smoke = compose_config(["+method=cril", "preset=smoke"])
    paper = compose_config(["+method=cril", "preset=paper"])
    assert smoke.generator.steps < paper.generator.steps
    assert paper.train.batch_size == 1024
    # the closed-loop stop rule: 0.99 where 100 demonstrations make the policy confident, 0.9 at 20 (whose records
    # were made at it); every method of a preset alike
    assert {compose_config([f"+method={m}", "preset=paper"]).eval.stop_threshold for m in ("joint", "cril")} == {0.99}
    assert {compose_config([f"+method={m}"]).eval.stop_threshold for m in ("joint", "cril")} == {0.9}
    # the GANs' task bias: on at the CPU budgets, the paper's recipe at the paper's; it reaches every GAN
    assert smoke.generator.task_bias and not paper.generator.task_bias
    assert compose_config(["+method=tdgr"]).generator.task_bias
    assert compose_config(["+method=dgr", "preset=paper"]).generator.task_bias is False
    # the number of bias images is one budget rule too: every GAN generator reads it, one image by default (the
    # paper preset leaves it there), four in the quick preset
    assert {compose_config([f"+method={m}", "preset=smoke"]).generator.task_bias_modes
            for m in ("cril", "dgr", "tdgr")} == {1}
    assert {compose_config([f"+method={m}"]).generator.task_bias_modes for m in ("cril", "dgr", "tdgr")} == {4}
    # what a video clip is, one budget rule for every video generator: MoCoGAN's contiguous clips by default
    assert compose_config(["+method=tdgr", "preset=paper"]).generator.clip_span == "contiguous"
    assert compose_config(["+method=tdgr", "preset=smoke", "budget.video_span=contiguous"]).generator.clip_span == (
        "contiguous")
    assert {compose_config(["+method=tdgr", f"preset={p}"]).generator.clip_span for p in ("quick", "smoke")} == {"whole"}
    # the quick preset's replay rules reach every method they apply to alike
    quick = {m: compose_config([f"+method={m}"]) for m in ("cril", "cril_vae", "dgr", "tdgr")}
    assert {c.replay.soft_labels for c in quick.values()} == {True}
    assert {quick[m].predictor.skips for m in ("cril", "cril_vae")} == {True}
    assert {quick[m].predictor.steps for m in ("cril", "cril_vae")} == {1000}
    assert paper.replay.soft_labels is False and paper.predictor.skips is False
    assert {compose_config([f"+method={m}", "budget.gan_task_bias_modes=3"]).generator.task_bias_modes
            for m in ("cril", "dgr", "tdgr")} == {3}
    # soft replay labels are one rule for the three strategies that label their replay with the previous policy
    assert {compose_config([f"+method={m}", "budget.soft_labels=true", "preset=paper"]).replay.soft_labels
            for m in ("cril", "cril_vae", "dgr", "tdgr")} == {True}
    assert compose_config(["+method=dgr", "budget.soft_labels=true", "replay.soft_labels=false"]).replay.soft_labels is False
    # the predictor's skips: a budget knob on the paper's predictor; the unet option has them whatever it says
    for m in ("cril", "cril_vae"):
        assert compose_config([f"+method={m}", "budget.predictor_skips=true"]).predictor.skips is True
        assert compose_config([f"+method={m}", "preset=paper"]).predictor.skips is False
        assert compose_config([f"+method={m}", "predictor=unet", "preset=paper"]).predictor.skips is True
    assert (smoke.predictor.rollout_steps, paper.predictor.rollout_steps) == (4, 1)  # the paper's single transitions


def test_ten_task_preset_is_the_quick_budget_over_the_papers_sequence():
    from crilx.config import tasks_of

    ten, quick, paper = (compose_config(["+method=cril", f"preset={p}"]) for p in ("ten", "quick", "paper"))
    assert tasks_of(ten) == tasks_of(paper) and len(tasks_of(ten)) == 10
    for key in ("data.train_episodes", "train.epochs", "budget.generator_steps", "budget.gan_width"):
        assert OmegaConf.select(ten, key) == OmegaConf.select(quick, key), key
    assert ten.eval.episodes < quick.eval.episodes and ten.eval.final_episodes == 30


def test_budget_scale_shrinks_the_paper_steps_and_keeps_its_widths_and_data():
    full = compose_config(["+method=cril", "preset=paper"])
    small = compose_config(["+method=cril", "preset=paper", "budget.scale=0.01"])
    assert (full.train.epochs, full.generator.steps, full.predictor.steps) == (800, 20000, 20000)
    assert (small.train.epochs, small.generator.steps, small.predictor.steps) == (8, 200, 200)
    for key in ("train.batch_size", "data.train_episodes", "budget.gan_width", "budget.generator_batch"):
        assert OmegaConf.select(small, key) == OmegaConf.select(full, key), key
    tiny = compose_config(["+method=cril", "preset=paper", "budget.scale=0.00001"])
    assert tiny.train.epochs == 1 and tiny.generator.steps == 1  # never below one step


def test_imagination_ends_on_the_stop_peak_in_quick_and_smoke_and_on_argmax_in_the_paper_preset():
    ends = {p: compose_config(["+method=cril", f"preset={p}"]).replay.imagine_end
            for p in ("smoke", "quick", "ten", "paper")}
    assert ends == {"smoke": "peak", "quick": "peak", "ten": "argmax", "paper": "argmax"}


def test_unknown_method_names_what_exists():
    with pytest.raises(MissingConfigException) as e:
        compose_config(["+method=nope"])
    assert "cril" in str(e.value) and "rehearsal" in str(e.value)


def test_unknown_component_name_lists_the_registry():
    cfg = compose_config(["+method=finetune", "policy.name=resnet"])
    with pytest.raises(ConfigError, match="unknown policy 'resnet'; known: cnn"):
        validate(cfg)


def test_unknown_group_option_is_a_hydra_error():
    with pytest.raises(HydraException):
        compose_config(["+method=cril", "generator=diffusion"])


def test_every_config_file_names_a_registered_component_and_back():
    regs = registries()
    for group in ("policy", "replay", "generator", "predictor", "logger"):
        names = set()
        for option in group_options(group):
            node = compose_config(["+method=finetune", f"{group}={option}"])[group]
            assert node.name in regs[group], f"conf/{group}/{option}.yaml names unknown '{node.name}'"
            assert node.name == option, f"conf/{group}/{option}.yaml should be named for its component"
            names.add(node.name)
        assert set(regs[group].names()) == names, f"{group}: registered without a config file"
