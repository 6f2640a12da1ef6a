"""`crilx-data`: user mistakes give one line and exit 2; collect, import and show work end to end."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import crilx.data.collect as col
from crilx.cli.data import main
from crilx.data.store import DemoStore
from test_collect import scripted_attempts


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "\n" not in err and "Traceback" not in err
    return err


def test_unknown_task_for_experts(capsys):
    assert main(["experts", "--tasks", "nope-v3"]) == 2
    err = one_line_error(capsys)
    assert err.startswith("error: unknown task 'nope-v3'; known: ") and "reach-v3" in err


def test_unknown_task_for_show(tmp_path, capsys):
    assert main(["show", "nope-v3", f"data.root={tmp_path}"]) == 2
    assert one_line_error(capsys).startswith("error: unknown task 'nope-v3'; known: ")


def test_console_script_prints_no_traceback(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "crilx.cli.data", "collect", f"data.root={tmp_path}", "task_sequence.tasks=[nope-v3]"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == [
        "error: unknown task 'nope-v3'; known: " + r.stderr.split("known: ")[1].strip()
    ]


def test_bad_override_is_one_line(tmp_path, capsys):
    assert main(["collect", f"data.root={tmp_path}", "data.seed=abc"]) == 2
    assert "data.seed" in one_line_error(capsys)


def test_collect_nothing_for_synthetic_sequence(tmp_path, capsys):
    assert main(["collect", f"data.root={tmp_path}", "task_sequence=synthetic"]) == 2
    assert "synthetic" in one_line_error(capsys)


def test_collect_then_second_call_collects_nothing(tmp_path, monkeypatch, capsys):
    args = [
        "collect",
        f"data.root={tmp_path}",
        "preset=smoke",
        "task_sequence.limit=1",
        "data.workers=1",
        "progress=false",
    ]
    calls = []
    scripted_attempts(monkeypatch, calls=calls)
    assert main(args) == 0
    out = capsys.readouterr().out
    assert f"demonstrations in {tmp_path}" in out and "reach-v3" in out and "5 episodes" in out
    assert len(calls) == 5  # smoke: 3 training + 2 held-out
    calls.clear()
    assert main(args) == 0
    assert calls == []


def test_import_then_show(tmp_path, capsys):
    src = tmp_path / "demos.npz"
    rng = np.random.default_rng(0)
    np.savez(
        src,
        frames=rng.integers(0, 256, (6, 64, 64, 3), dtype=np.uint8),
        actions=np.array([1, 3, 0, 5, 6, 0]),
        episode_ends=np.array([3, 6]),
    )
    root = tmp_path / "store"
    assert main(["import", str(src), "--task", "my-task", "--root", str(root)]) == 0
    assert "my-task" in capsys.readouterr().out
    assert DemoStore(root).imported_tasks() == ["my-task"]
    png = tmp_path / "sheet.png"
    assert main(["show", "my-task", "--out", str(png), f"data.root={root}"]) == 0
    assert png.stat().st_size > 0 and "2 of 2 episodes" in capsys.readouterr().out


def test_bad_import_is_one_line_naming_the_file(tmp_path, capsys):
    src = tmp_path / "bad.npz"
    np.savez(src, frames=np.zeros((2, 64, 64, 3), np.uint8), actions=np.array([1, 0]), episode_ends=np.array([2, 1]))
    assert main(["import", str(src), "--task", "t", "--root", str(tmp_path / "store")]) == 2
    assert "bad.npz" in one_line_error(capsys)


def test_experts_exit_status_follows_the_bar(monkeypatch, capsys):
    def fake(tasks, episodes, seed, workers, **_):
        rate = {"push-v3": 0.9}
        return [
            {"task": t, "success_rate": rate.get(t, 1.0), "mean_len": 10.0, "min_len": 5, "max_len": 15} for t in tasks
        ]

    monkeypatch.setattr(col, "expert_report", fake)
    assert main(["experts", "--tasks", "reach-v3", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["tasks"][0]["success_rate"] == 1.0
    assert main(["experts", "--tasks", "reach-v3", "push-v3"]) == 1
    captured = capsys.readouterr()
    assert "push-v3" in captured.err and "reach-v3" in captured.out


@pytest.mark.slow
def test_experts_json_on_reach(capsys):
    assert main(["experts", "--tasks", "reach-v3", "--episodes", "2", "--workers", "1", "--json"]) == 0
    (row,) = json.loads(capsys.readouterr().out)["tasks"]
    assert set(row) == {"task", "success_rate", "mean_len", "min_len", "max_len"} and row["success_rate"] == 1.0
    assert 1 < row["min_len"] <= row["mean_len"] <= row["max_len"] <= 81  # reach's cap of 80 moves, plus the stop
