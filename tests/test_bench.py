"""The training benchmarks still drive the models' own steps (they reach into the step functions, so a
refactor of a model can break `make bench` without any other test noticing)."""

from __future__ import annotations

import torch

from crilx.bench.run import bench_cril_generation, bench_policy, bench_predictor, bench_wgangp

CPU = torch.device("cpu")


def test_training_benchmarks_run_and_report_ratios():
    for out in (bench_policy(2, 4, CPU), bench_predictor(2, 4, CPU, 8), bench_wgangp(5, 4, CPU, 8)):
        assert out["pipeline_samples_s"] > 0 and out["model_samples_s"] > 0 and out["ratio"] > 0


def test_cril_generation_benchmark_runs():
    out = bench_cril_generation(2, 3, CPU, 8)
    assert all(v > 0 for v in out.values() if isinstance(v, float))
