"""W&B runs offline into the run dir by default, grouped by sweep/method and tagged with the seed; jsonl always."""

from __future__ import annotations

import json

from conftest import run_tiny


def test_wandb_offline_run_is_written_locally(tmp_path, monkeypatch):
    monkeypatch.delenv("WANDB_MODE", raising=False)
    run_tiny(tmp_path, "finetune", "logger=wandb", "sweep=mysweep")
    run_dir = tmp_path / "out" / "finetune"
    offline = list((run_dir / "wandb").glob("offline-run-*"))
    assert len(offline) == 1, list((run_dir / "wandb").iterdir())
    assert list(offline[0].glob("*.wandb")), "the offline run file must exist"
    assert next(offline[0].glob("*.wandb")).stat().st_size > 0, "the offline run must hold the logged data"
    events = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    assert {"start", "curve", "stage_done", "summary"} <= {e.get("event") for e in events}


def test_wandb_config_groups_and_tags(tmp_path, monkeypatch):
    import wandb

    seen = {}
    real_init = wandb.init

    def spy(**kwargs):
        seen.update(kwargs)
        return real_init(**kwargs)

    monkeypatch.setattr(wandb, "init", spy)
    run_tiny(tmp_path, "rehearsal", "logger=wandb", "sweep=grouped", "seed=3")
    assert seen["mode"] == "offline"
    assert seen["group"] == "grouped/rehearsal" and "seed=3" in seen["tags"] and seen["project"] == "crilx"
    assert seen["config"]["method"]["name"] == "rehearsal"


def test_replay_grids_and_rollout_gifs_reach_wandb(tmp_path, monkeypatch):
    monkeypatch.delenv("WANDB_MODE", raising=False)
    run_tiny(tmp_path, "cril", "logger=wandb")
    run_dir = tmp_path / "out" / "cril"
    events = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    images = {e["key"] for e in events if e.get("event") == "image"}
    videos = {e["key"] for e in events if e.get("event") == "video"}
    assert "replay/task2/first_frames" in images
    assert {"rollouts/synth-red", "rollouts/synth-green"} <= videos
    media = list((run_dir / "wandb").rglob("media/**/*.*"))
    assert any(p.suffix == ".png" for p in media) and any(p.suffix == ".gif" for p in media), media
