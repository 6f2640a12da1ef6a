"""The training benchmarks still drive the models' own steps (they reach into the step functions, so a
refactor of a model can break `make bench` without any other test noticing)."""

from __future__ import annotations

import math

import torch

from crilx.bench.run import (
    _fake,
    bench_cril_generation,
    bench_policy,
    bench_policy_precision,
    bench_predictor,
    bench_wgangp,
    conv_limit,
    flops_figures,
    format_table,
)
from crilx.models.policy import CNNPolicy
from crilx.train.augment import AugmentConfig
from crilx.train.policy_trainer import PolicyTrainer, native_bf16

CPU = torch.device("cpu")


def test_training_benchmarks_run_and_report_ratios():
    for out in (bench_policy(2, 4, CPU), bench_predictor(2, 4, CPU, 8), bench_predictor(2, 4, CPU, 8, "unet"),
                bench_wgangp(5, 4, CPU, 8)):
        assert out["pipeline_samples_s"] > 0 and out["model_samples_s"] > 0 and out["ratio"] > 0
    gan = bench_wgangp(5, 8, CPU, 8)
    assert gan["gp_samples"] == 2 and gan["gp_subset_samples_s"] > 0
    assert math.isclose(gan["gp_subset_vs_full"], gan["gp_subset_samples_s"] / gan["model_samples_s"])


def test_flop_figures_set_training_against_the_conv_limit():
    limit = conv_limit(1, CPU, batch=2)
    assert limit["flops_per_step"] == 3 * 2 * (2 * 128 * 32 * 32 * 64 * 9)  # forward, grad input, grad weight
    results = {"policy": bench_policy(2, 4, CPU), "wgangp_critic": bench_wgangp(5, 4, CPU, 8)}
    critic = results["wgangp_critic"]
    assert critic["flops_per_sample"] > critic["critic_step_flops_per_sample"] > 0  # the generator's share on top
    flops = flops_figures(results, limit)
    for key in ("policy", "wgangp_critic"):
        f = flops[key]
        assert f["flops_per_sample"] > 0 and f["model_flop_s"] > 0 and f["pipeline_flop_s"] > 0
        assert math.isclose(f["model_ratio"], f["model_flop_s"] / limit["flop_s"])


def test_precision_benchmark_measures_or_says_why_not():
    out = bench_policy_precision(2, 4, CPU)
    assert set(out["rows"]) == {"fp32", "channels_last", "bf16", "bf16_channels_last"}
    assert out["native_bf16"] == native_bf16(CPU)
    for name, row in out["rows"].items():
        if "bf16" in name and not out["native_bf16"]:
            assert row["skipped"]
        else:
            assert row["model_samples_s"] > 0 and row["vs_fp32"] > 0


def test_format_table_shows_the_new_figures():
    r = {
        "machine": {"device": "cpu", "gpu": None, "threads": 1},
        "collection": {"collect_fps": 1.0, "render_fps": 1.0, "render_plus_physics_fps": 1.0, "ratio": 1.0,
                       "ratio_vs_simulator": 1.0, "physics_fps": 1.0},
        **{k: {"batch": 4, "pipeline_samples_s": 1.0, "model_samples_s": 2.0, "ratio": 0.5, "flops_per_sample": 1e6}
           for k in ("policy", "predictor", "predictor_unet", "wgangp_critic")},
        "cril_generation": {"frames_s": 1.0}, "rollouts": {"episodes_s": 1.0, "moves_s": 1.0},
        "paper_data": {"gib": 0.5}, "quick_runs": [],
        "policy_precision": {"batch": 4, "native_bf16": False, "rows": {
            "fp32": {"model_samples_s": 2.0, "vs_fp32": 1.0}, "channels_last": {"model_samples_s": 3.0, "vs_fp32": 1.5},
            "bf16": {"skipped": "no native bf16"}, "bf16_channels_last": {"skipped": "no native bf16"}}},
    }
    r["flops"] = flops_figures(r, {"flop_s": 4e6, "shape": "conv"})
    r["wgangp_critic"].update(gp_samples=1, gp_subset_samples_s=3.0, gp_subset_vs_full=1.5)
    table = format_table(r)
    assert "penalty on 1" in table and "generator.gp_samples=1" in table
    assert "conv limit GFLOP/s" in table and "policy model GFLOP/s" in table
    assert "WGAN-GP critic pipeline GFLOP/s" in table and "policy samples/s channels-last" in table
    assert "skipped" in table
    assert "U-Net predictor samples/s" in table


def _trained(seed: int = 0, **settings) -> tuple[PolicyTrainer, dict]:
    torch.manual_seed(seed)
    trainer = PolicyTrainer(CNNPolicy(), 1e-3, AugmentConfig(), CPU, seed=seed, **settings)
    return trainer, trainer.fit(_fake(100), 4, 8)


def test_channels_last_and_bf16_train_to_finite_losses():
    for settings in ({"channels_last": True}, {"bf16": True}, {"channels_last": True, "bf16": True}):
        trainer, out = _trained(**settings)
        assert out["final_loss"] is not None and math.isfinite(out["final_loss"]), settings
        assert all(torch.isfinite(p).all() and p.dtype == torch.float32 for p in trainer.policy.parameters())
    trainer, _ = _trained(channels_last=True)
    assert trainer.policy.features[0].weight.is_contiguous(memory_format=torch.channels_last)


def test_settings_off_train_exactly_as_before():
    plain, plain_out = _trained()
    off, off_out = _trained(channels_last=False, bf16=False)
    assert off_out["final_loss"] == plain_out["final_loss"]
    assert all(torch.equal(a, b) for a, b in zip(plain.policy.parameters(), off.policy.parameters()))


def test_weight_average_ends_the_fit_on_the_moving_average_of_the_same_path():
    """The average does not change the updates; the fit ends with the policy set to their moving average."""
    torch.manual_seed(0)
    raw = PolicyTrainer(CNNPolicy(), 1e-3, AugmentConfig(), CPU, seed=0)
    path = [[p.detach().clone() for p in raw.policy.parameters()]]
    raw.fit(_fake(100), 4, 8, on_step=lambda *_: path.append([p.detach().clone() for p in raw.policy.parameters()]))
    average = path[0]
    for weights in path[1:]:
        average = [a + 0.25 * (w - a) for a, w in zip(average, weights)]
    averaged, _ = _trained(weight_average=0.75)
    got = list(averaged.policy.parameters())
    assert all(torch.allclose(g, a, atol=1e-6) for g, a in zip(got, average))
    assert not all(torch.allclose(g, w, atol=1e-6) for g, w in zip(got, path[-1]))  # not the last weights


def test_native_bf16_is_a_bool():
    assert isinstance(native_bf16(), bool)


def test_cril_generation_benchmark_runs():
    out = bench_cril_generation(2, 3, CPU, 8)
    assert all(v > 0 for v in out.values() if isinstance(v, float))
