"""The continual loop on the synthetic family: forgetting is real, results follow their schema, resume is exact."""

from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import run_tiny

SCHEMA = {
    "method": str, "seed": int, "sweep": str, "tasks": list, "accuracy": list, "curve": list, "timings": dict,
    "config": dict, "versions": dict, "data_access": list, "memory_bytes": int, "task_boundaries": list,
    "status": str, "offline": bool,
}


def test_finetune_forgets_task_one_and_rehearsal_does_not(tmp_path):
    budget = ["train.steps=100", "train.batch_size=32", "train.lr=3e-3", "data.train_episodes=10",
              "data.heldout_episodes=4", "eval.episodes=0", "eval.final_episodes=0", "train.curve_every=50", "policy.augment.erasing_p=0",
              "policy.augment.blur_p=0"]
    ft = run_tiny(tmp_path / "ft", "finetune", *budget)
    rh = run_tiny(tmp_path / "rh", "rehearsal", *budget)
    ft_before, ft_after = ft["accuracy"][0][0], ft["accuracy"][1][0]
    rh_before, rh_after = rh["accuracy"][0][0], rh["accuracy"][1][0]
    # margins far from what floating-point differences between CPUs move (measured on AVX2 and AVX-512/AMX:
    # task 1 at 1.0 first; finetune 0.0-0.03 after task 2, rehearsal 0.94-0.97; task 2 at 0.8-1.0 for both)
    assert ft_before > 0.8 and rh_before > 0.8, "task 1 should be learned first"
    assert ft_after < ft_before - 0.5, f"finetune should forget task 1: {ft_before:.2f} -> {ft_after:.2f}"
    assert rh_after > 0.7, f"rehearsal should keep task 1: {rh_before:.2f} -> {rh_after:.2f}"
    assert rh_after > ft_after + 0.5, f"rehearsal should keep task 1 far better: {rh_after:.2f} vs {ft_after:.2f}"
    assert rh["accuracy"][1][1] > 0.6 and ft["accuracy"][1][1] > 0.6, "task 2 should be learned by both"


def test_results_json_follows_its_schema(tmp_path):
    out = run_tiny(tmp_path, "finetune")
    on_disk = json.loads((tmp_path / "out" / "finetune" / "results.json").read_text())
    assert on_disk["accuracy"] == out["accuracy"]
    for key, kind in SCHEMA.items():
        assert isinstance(on_disk[key], kind), key
    r = on_disk["accuracy"]
    assert len(r) == 2 and r[0][1] is None and all(0 <= v <= 1 for v in (r[0][0], r[1][0], r[1][1]))
    assert on_disk["status"] == "complete" and on_disk["tasks"] == ["synth-red", "synth-green"]
    assert len(on_disk["success"]) == 2 and on_disk["expert_success"] == [1.0, 1.0]
    steps = [p["step"] for p in on_disk["curve"]]
    assert steps == sorted(steps) and steps[-1] == 24 and on_disk["task_boundaries"] == [0, 12]
    assert (tmp_path / "out" / "finetune" / "metrics.jsonl").read_text().count("\n") > 4
    assert sorted(p.name for p in (tmp_path / "out" / "finetune" / "checkpoints").glob("*.pt")) == [
        "stage1.pt", "stage2.pt"]


def test_joint_trains_one_stage_on_every_task(tmp_path):
    out = run_tiny(tmp_path, "joint")
    assert out["offline"] and len(out["accuracy"]) == 1 and None not in out["accuracy"][0]
    reads = {(a["stage"], a["task"]) for a in out["data_access"] if a["split"] == "train"}
    assert reads == {(0, 0), (0, 1)}


def test_rehearsal_accounts_for_its_buffer(tmp_path):
    out = run_tiny(tmp_path, "rehearsal")
    assert out["memory_bytes"] > 3 * 64 * 64 * 3 * 2  # at least the frames of both tasks' demonstrations


@pytest.mark.parametrize("method", ["finetune", "cril"])
def test_a_finished_run_is_skipped_and_a_killed_one_resumes_to_the_same_result(tmp_path, method):
    from crilx.checkpoint import load_latest

    full = run_tiny(tmp_path / "a", method)
    run_dir = tmp_path / "b" / "out" / method
    first = run_tiny(tmp_path / "b", method)
    # simulate a kill after stage 1: drop stage 2's checkpoint and mark the results partial
    (run_dir / "checkpoints" / "stage2.pt").unlink()
    (run_dir / "checkpoints" / "stage2.sha256").unlink()
    partial = dict(first, status="partial")
    (run_dir / "results.json").write_text(json.dumps(partial))
    assert load_latest(run_dir / "checkpoints")["parts"]["state"]["stages_done"] == 1
    resumed = run_tiny(tmp_path / "b", method)
    assert resumed["accuracy"] == full["accuracy"]
    assert [p["accuracy"] for p in resumed["curve"]] == [p["accuracy"] for p in full["curve"]]
    assert resumed["success"] == full["success"] and resumed["rollouts"] == full["rollouts"]
    assert [s["replay_frames_per_task"] for s in resumed["spent"]["stages"]] == \
        [s["replay_frames_per_task"] for s in full["spent"]["stages"]]
    assert [s.get("fidelity") for s in resumed["replay_stats"]] == [s.get("fidelity") for s in full["replay_stats"]]
    # the ledger's training reads are the same; a resumed process re-reads held-out data for evaluation, and says so
    def train_reads(r):
        return [a for a in r["data_access"] if a["split"] == "train"]

    assert train_reads(resumed) == train_reads(full)
    again = run_tiny(tmp_path / "b", method)
    assert again["timings"]["total"] == resumed["timings"]["total"], "a finished run must not run again"


def test_a_finished_run_made_from_other_expert_versions_is_refused_not_skipped(tmp_path):
    from crilx.run import RunConflictError

    first = run_tiny(tmp_path, "finetune")
    assert set(first["experts"]) == set(first["tasks"]) and all(first["experts"].values())
    results = tmp_path / "out" / "finetune" / "results.json"
    task = first["tasks"][0]
    results.write_text(json.dumps(dict(first, experts={**first["experts"], task: "0"})))  # an older expert's data
    with pytest.raises(RunConflictError, match=f"other expert versions \\({task} 0 -> "):
        run_tiny(tmp_path, "finetune")
    results.write_text(json.dumps({k: v for k, v in first.items() if k != "experts"}))  # a record from before
    assert run_tiny(tmp_path, "finetune")["timings"] == first["timings"]  # skipped, as before


def test_same_seed_same_metrics_other_seed_other_metrics(tmp_path):
    a = run_tiny(tmp_path / "a", "finetune")
    b = run_tiny(tmp_path / "b", "finetune")
    c = run_tiny(tmp_path / "c", "finetune", "seed=1")
    assert a["accuracy"] == b["accuracy"] and a["curve"] == b["curve"]
    assert np.asarray(a["curve"][-1]["loss"]) != np.asarray(c["curve"][-1]["loss"])


def test_rollouts_in_worker_processes_match_rollouts_in_process(tmp_path):
    here = run_tiny(tmp_path / "a", "finetune", "eval.episodes=3", "eval.workers=1")
    pool = run_tiny(tmp_path / "b", "finetune", "eval.episodes=3", "eval.workers=2")
    assert here["success"] == pool["success"] and here["accuracy"] == pool["accuracy"]


def test_replay_models_learn_from_the_mix_the_policy_trained_on(tmp_path, monkeypatch):
    """The strategy gets the loop's own mix (real then replay), so a stage's frames are not copied a second time."""
    from crilx.replay.dgr import DGR

    seen = []
    original = DGR.after_task

    def spy(self, ctx, real, mixed):
        seen.append((real.num_frames, mixed.num_frames, np.asarray(mixed.frames[:1]).copy(),
                     np.asarray(real.frames[:1]).copy()))
        return original(self, ctx, real, mixed)

    monkeypatch.setattr(DGR, "after_task", spy)
    out = run_tiny(tmp_path, "dgr")
    replayed = [sum(s["replay_frames_per_task"].values()) for s in out["spent"]["stages"]]
    assert replayed[0] == 0 and replayed[1] > 0
    assert [m for _, m, *_ in seen] == [r + p for (r, *_), p in zip(seen, replayed)]
    assert all(np.array_equal(first_mixed, first_real) for *_, first_mixed, first_real in seen), \
        "the mix starts with the new task's real frames"
