"""Collection: only what is missing, first successes in attempt order, resumable, collected once under a lock.

The fast tests replace the expert attempt with a scripted stand-in (which attempts fail is
chosen by the test); the slow ones run reach-v3 in the simulator on a few episodes.
"""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import crilx.data.collect as col
from crilx.data.collect import collect
from crilx.data.seeds import episode_seed
from crilx.data.store import DemoSpec, DemoStore
from crilx.experts import make_expert
from crilx.sim.env import EnvSettings
from crilx.sim.rollout import Episode
from crilx.sources import specs_from_config

REACH = make_expert("reach-v3").version


def scripted_attempts(monkeypatch, fail=frozenset(), calls=None, stop_after=None):
    """Replace the simulator attempt: attempt k fails if k is in `fail`; its frames are all k."""

    def attempt(job):
        if stop_after is not None and calls is not None and len(calls) >= stop_after:
            raise KeyboardInterrupt
        if calls is not None:
            calls.append(job.index)
        ok = job.index not in fail
        length = 3 + job.index % 3
        frames = np.full((length, 64, 64, 3), job.index, np.uint8)
        actions = np.append(np.ones(length - 1), 0).astype(np.int64)
        col._save_attempt(Path(job.out), Episode(frames, actions, ok, job.seed))
        return col._Result(job.index, ok, length)

    monkeypatch.setattr(col, "_attempt", attempt)


def spec(task="reach-v3", episodes=3, seed=0):
    return DemoSpec(task, episodes, seed, expert_version=REACH)


def test_keeps_first_successes_in_attempt_order_and_counts_failures(tmp_path, monkeypatch):
    calls = []
    scripted_attempts(monkeypatch, fail={1, 4}, calls=calls)
    s, store = spec(episodes=4), DemoStore(tmp_path)
    tr = collect([s], store, workers=1, progress=False)["reach-v3"]
    assert [int(tr.episode(i)[0][0, 0, 0, 0]) for i in range(4)] == [0, 2, 3, 5]
    assert sorted(calls) == [0, 1, 2, 3, 4, 5]
    m = store.manifest(s)
    assert m["episodes_attempted"] == 6 and m["episodes_failed"] == 2
    assert m["expert_success_rate"] == pytest.approx(4 / 6)
    assert m["seeds"] == [episode_seed(0, "reach-v3", "demo", k) for k in (0, 2, 3, 5)]
    assert not store.partial_path(s).exists()


def test_valid_store_is_reused_without_attempts(tmp_path, monkeypatch):
    scripted_attempts(monkeypatch)
    s, store = spec(), DemoStore(tmp_path)
    first = collect([s], store, workers=1, progress=False)["reach-v3"]
    calls = []
    scripted_attempts(monkeypatch, calls=calls)
    again = collect([s], store, workers=1, progress=False)["reach-v3"]
    assert calls == []
    np.testing.assert_array_equal(first.frames, again.frames)


def test_corrupt_store_is_rebuilt(tmp_path, monkeypatch):
    scripted_attempts(monkeypatch)
    s, store = spec(), DemoStore(tmp_path)
    clean = np.array(collect([s], store, workers=1, progress=False)["reach-v3"].frames)
    f = store.path(s) / "frames.npy"
    f.write_bytes(f.read_bytes()[:-10])
    assert not store.has(s)
    calls = []
    scripted_attempts(monkeypatch, calls=calls)
    tr = collect([s], store, workers=1, progress=False)["reach-v3"]
    assert calls == [0, 1, 2] and store.has(s)
    np.testing.assert_array_equal(tr.frames, clean)


def test_interrupted_collection_resumes_to_the_same_store(tmp_path, monkeypatch):
    s = spec(episodes=4)
    scripted_attempts(monkeypatch, fail={2})
    clean = collect([s], DemoStore(tmp_path / "clean"), workers=1, progress=False)["reach-v3"]
    calls = []
    scripted_attempts(monkeypatch, fail={2}, calls=calls, stop_after=3)
    store = DemoStore(tmp_path / "resumed")
    with pytest.raises(KeyboardInterrupt):
        collect([s], store, workers=1, progress=False)
    assert not store.has(s) and len(list(store.partial_path(s).glob("attempt-*.npz"))) == 3
    calls.clear()
    scripted_attempts(monkeypatch, fail={2}, calls=calls)
    tr = collect([s], store, workers=1, progress=False)["reach-v3"]
    assert calls == [3, 4]  # only the attempts that had not finished
    np.testing.assert_array_equal(tr.frames, clean.frames)
    np.testing.assert_array_equal(tr.episode_ends, clean.episode_ends)
    assert store.manifest(s)["episodes_attempted"] == 5


def test_several_specs_get_their_position_as_task_id(tmp_path, monkeypatch):
    scripted_attempts(monkeypatch)
    a, b = spec("reach-v3", 2), spec("push-v3", 3)
    out = collect([a, b], DemoStore(tmp_path), workers=1, progress=False)
    assert list(out) == ["reach-v3", "push-v3"]
    assert out["reach-v3"].task.tolist() == [0, 0] and out["push-v3"].task.tolist() == [1, 1, 1]
    with pytest.raises(ValueError, match="once"):
        collect([a, a], DemoStore(tmp_path), workers=1, progress=False)


def test_specs_from_config_follow_the_sequence_and_settings():
    from crilx.config import compose_config

    cfg = compose_config(["preset=quick", "data.seed=5", "data.train_episodes=7", "data.heldout_episodes=2"])
    specs = specs_from_config(cfg)
    assert [s.task for s in specs] == ["reach-v3", "button-press-v3", "drawer-open-v3"]
    assert all(s.episodes == 9 and s.seed == 5 and s.env == EnvSettings(goal_marker=True) for s in specs)
    assert specs_from_config(compose_config(["preset=paper"]))[0].env == EnvSettings()  # the paper's frames
    shadowed = specs_from_config(compose_config(["preset=quick", "data.env.shadows=true"]))
    assert shadowed[0].env.shadows and shadowed[0].key() != specs_from_config(compose_config(["preset=quick"]))[0].key()


# -- in the simulator ----------------------------------------------------------------------------

CHILD = """
import sys
from pathlib import Path
import crilx.data.collect as col
from crilx.data.store import DemoSpec, DemoStore

if __name__ == "__main__":
    spec, root, log = DemoSpec.from_dict(eval(sys.argv[1])), sys.argv[2], Path(sys.argv[3])
    run = col._attempt
    def counted(job):
        with open(log, "a") as f:
            f.write(f"{job.index}\\n")
        return run(job)
    col._attempt = counted
    tr = col.collect([spec], DemoStore(root), workers=1, progress=False)[spec.task]
    import hashlib
    print(hashlib.sha256(bytes(tr.frames)).hexdigest())
"""


def child(s: DemoSpec, root: Path, log: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-c", CHILD, repr(s.as_dict()), str(root), str(log)], stdout=subprocess.PIPE, text=True
    )


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """An uninterrupted collection of 4 reach-v3 episodes."""
    root = tmp_path_factory.mktemp("reference")
    s = spec(episodes=4)
    collect([s], DemoStore(root), workers=1, progress=False)
    return DemoStore(root), s


@pytest.mark.slow
def test_killed_collection_resumes_to_the_same_arrays(tmp_path, reference):
    ref_store, s = reference
    store = DemoStore(tmp_path)
    proc = child(s, tmp_path, tmp_path / "log")
    deadline = time.time() + 300
    while len(list(store.partial_path(s).glob("attempt-*.npz"))) < 2 and proc.poll() is None:
        assert time.time() < deadline, "collection made no progress"
        time.sleep(0.1)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not store.has(s)
    done_before = len(list(store.partial_path(s).glob("attempt-*.npz")))
    assert 2 <= done_before < 4
    tr = collect([s], store, workers=2, progress=False)["reach-v3"]  # and with another worker count
    ref = ref_store.load(s)
    np.testing.assert_array_equal(tr.frames, ref.frames)
    np.testing.assert_array_equal(tr.actions, ref.actions)
    np.testing.assert_array_equal(tr.episode_ends, ref.episode_ends)
    np.testing.assert_array_equal(store.seeds(s), ref_store.seeds(s))
    assert store.manifest(s)["episodes_attempted"] == ref_store.manifest(s)["episodes_attempted"]


@pytest.mark.slow
def test_two_processes_collect_once(tmp_path):
    s = spec(episodes=2, seed=1)
    procs = [child(s, tmp_path / "data", tmp_path / f"log{i}") for i in range(2)]
    digests = [p.communicate(timeout=300)[0].strip() for p in procs]
    assert all(p.returncode == 0 for p in procs)
    counts = [
        len((tmp_path / f"log{i}").read_text().split()) if (tmp_path / f"log{i}").exists() else 0 for i in range(2)
    ]
    store = DemoStore(tmp_path / "data")
    assert sorted(counts)[0] == 0 and sum(counts) == store.manifest(s)["episodes_attempted"]
    assert digests[0] == digests[1] == hashlib.sha256(bytes(store.load(s).frames)).hexdigest()


def test_dart_collection_keeps_the_experts_labels_and_the_executed_moves(tmp_path):
    """Under noise, some executed moves differ from the expert's decisions; the labels are the decisions, the
    store keeps both, and a transition model reads the executed moves."""
    s = DemoSpec("reach-v3", 2, 0, expert_version=REACH, dart_noise=0.3)
    store = DemoStore(tmp_path)
    tr = collect([s], store, workers=1, progress=False)["reach-v3"]
    assert tr.moves is not None and len(tr.moves) == tr.num_frames
    differ = tr.moves != tr.actions
    assert 0 < differ.sum() < tr.num_frames
    assert np.all(tr.moves[differ] != 0) and np.all(tr.actions[tr.episode_ends - 1] == 0)  # stops never perturbed
    _, _, moved = tr.transitions()
    assert np.array_equal(moved, tr.moves[np.flatnonzero(~np.isin(np.arange(tr.num_frames), tr.episode_ends - 1))])
    man = store.manifest(s)
    assert man["perturbed_moves"] == int(differ.sum()) and "moves.npy" in man["sha256"]
    again = collect([s], store, workers=1, progress=False)["reach-v3"]  # reused, moves included
    np.testing.assert_array_equal(again.moves, tr.moves)


def test_dart_draws_are_seeded_and_leave_stops_alone():
    a, b = col.dart_perturbation(0.5, 11), col.dart_perturbation(0.5, 11)
    draws = [a(3) for _ in range(200)]
    assert draws == [b(3) for _ in range(200)]
    assert 40 < sum(d != 3 for d in draws) < 160 and 0 not in draws
    assert col.dart_perturbation(0.0, 11) is None
