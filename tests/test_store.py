"""The demonstration store: keys, round trips, checksums, atomic replacement, splits, seeds, the viewer."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from crilx.data.seeds import episode_seed
from crilx.data.show import show, strip_indices
from crilx.data.split import split_episodes
from crilx.data.store import CorruptStoreError, DemoSpec, DemoStore, MissingStoreError
from crilx.sim.env import EnvSettings
from crilx.sim.rollout import Episode


def fake_episodes(n: int, seed: int = 0) -> list[Episode]:
    rng = np.random.default_rng(seed)
    eps = []
    for k in range(n):
        length = int(rng.integers(3, 9))
        frames = rng.integers(0, 256, (length, 64, 64, 3), dtype=np.uint8)
        actions = np.append(rng.integers(1, 7, length - 1), 0).astype(np.int64)
        eps.append(Episode(frames, actions, True, 1000 + k))
    return eps


SPEC = DemoSpec("reach-v3", 3, 7, expert_version="2")


# -- seeds -------------------------------------------------------------------------------------


def test_episode_seed_is_stable_across_processes_and_separates_purposes():
    here = [episode_seed(3, "reach-v3", p, k) for p in ("demo", "eval") for k in range(3)]
    code = "from crilx.data.seeds import episode_seed as s; print([s(3, 'reach-v3', p, k) for p in ('demo', 'eval') for k in range(3)])"
    there = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert json.loads(there) == here
    assert len(set(here)) == 6  # demo and eval resets never coincide here
    assert episode_seed(3, "reach-v3", "demo", 0) != episode_seed(3, "push-v3", "demo", 0)
    assert episode_seed(3, "reach-v3", "demo", 0) != episode_seed(4, "reach-v3", "demo", 0)
    assert all(0 <= s < 2**32 for s in here)


# -- keys --------------------------------------------------------------------------------------


def test_key_changes_with_every_setting():
    base = DemoSpec("reach-v3", 5, 0, EnvSettings(), "2", "metaworld")
    variants = [
        dataclasses.replace(base, task="push-v3"),
        dataclasses.replace(base, episodes=6),
        dataclasses.replace(base, seed=1),
        dataclasses.replace(base, expert_version="3"),
        dataclasses.replace(base, source="imported"),
        dataclasses.replace(base, env=EnvSettings(settle_steps=10)),
        dataclasses.replace(base, env=EnvSettings(camera="corner")),
        dataclasses.replace(base, env=EnvSettings(shadows=True)),
        dataclasses.replace(base, env=EnvSettings(reflections=True)),
        dataclasses.replace(base, env=EnvSettings(frame_size=32)),
        dataclasses.replace(base, dart_noise=0.2),
        dataclasses.replace(base, env=EnvSettings(goal_marker=True)),
        dataclasses.replace(base, env=EnvSettings(object_marker=True)),
        dataclasses.replace(base, env=EnvSettings(forward_at_reset=False)),
    ]
    keys = {v.key() for v in variants}
    assert len(keys) == len(variants) and base.key() not in keys
    assert DemoSpec("reach-v3", 5, 0, EnvSettings(), "2").key() == base.key()  # and only with a setting
    assert DemoSpec.from_dict(base.as_dict()) == base
    # noise-free specs keep the key they had before dart_noise existed
    legacy = {k: v for k, v in base.as_dict().items() if k != "dart_noise"}
    legacy["env"] = {k: v for k, v in legacy["env"].items()
                     if k not in ("goal_marker", "object_marker", "forward_at_reset", "grip")}  # and before the markers
    blob = json.dumps({"format": 1, **legacy}, sort_keys=True)
    before = __import__("hashlib").sha256(blob.encode()).hexdigest()[:16]
    # the data whose first frames drew an earlier episode's goal keeps its key; the redrawn data has its own
    assert dataclasses.replace(base, env=EnvSettings(forward_at_reset=False)).key() == before != base.key()


def test_the_grip_changes_the_key_only_of_a_task_whose_hand_it_closes():
    """grip=task closes the hand on push, sweep and sweep-into alone; every other task's data, and the open
    data of those three, keep the keys they had before the setting existed."""
    for task in ("reach-v3", "drawer-open-v3", "door-open-v3"):
        spec = DemoSpec(task, 5, 0, EnvSettings(), "1")
        assert dataclasses.replace(spec, env=EnvSettings(grip="task")).key() == spec.key()
    for task in ("push-v3", "sweep-v3", "sweep-into-v3"):
        spec = DemoSpec(task, 5, 0, EnvSettings(), "1")
        closed = dataclasses.replace(spec, env=EnvSettings(grip="task"))
        assert closed.key() != spec.key()
        assert DemoSpec.from_dict(closed.as_dict()) == closed


def test_spec_rejects_bad_values():
    with pytest.raises(ValueError, match="task name"):
        DemoSpec("../etc", 1, 0)
    with pytest.raises(ValueError, match="source"):
        DemoSpec("reach-v3", 1, 0, source="web")
    with pytest.raises(ValueError, match="at least one"):
        DemoSpec("reach-v3", 0, 0)
    with pytest.raises(ValueError, match="dart_noise"):
        DemoSpec("reach-v3", 1, 0, dart_noise=1.0)


# -- round trip --------------------------------------------------------------------------------


def test_round_trip_memory_mapped(tmp_path):
    store, eps = DemoStore(tmp_path), fake_episodes(3)
    assert not store.has(SPEC)
    with pytest.raises(MissingStoreError):
        store.load(SPEC)
    store.write(SPEC, eps, attempted=5)
    assert store.has(SPEC)
    tr = store.load(SPEC, task_id=4)
    assert isinstance(tr.frames, np.memmap) and isinstance(tr.actions, np.memmap)
    assert tr.num_episodes == 3 and list(tr.task) == [4, 4, 4]
    for k, e in enumerate(eps):
        f, a = tr.episode(k)
        np.testing.assert_array_equal(f, e.frames)
        np.testing.assert_array_equal(a, e.actions)
    np.testing.assert_array_equal(store.seeds(SPEC), [1000, 1001, 1002])
    m = store.manifest(SPEC)
    lengths = [e.length for e in eps]
    assert m["episodes"] == 3 and m["frames"] == sum(lengths) and m["episodes_attempted"] == 5
    assert m["expert_success_rate"] == pytest.approx(3 / 5) and m["episodes_failed"] == 2
    assert m["lengths"] == {"min": min(lengths), "mean": pytest.approx(np.mean(lengths)), "max": max(lengths)}
    assert set(m["sha256"]) == {"frames.npy", "actions.npy", "episode_ends.npy", "seeds.npy"}
    assert set(m["versions"]) >= {"metaworld", "mujoco", "numpy"}
    assert m["renderer"]["camera"] == "topview" and m["seeds"] == [1000, 1001, 1002]
    assert store.path(SPEC) == tmp_path / "reach-v3" / SPEC.key()


def test_write_checks_the_episode_count(tmp_path):
    with pytest.raises(ValueError, match="wants 3"):
        DemoStore(tmp_path).write(SPEC, fake_episodes(2), attempted=2)
    assert not DemoStore(tmp_path).path(SPEC).exists()


def test_rewrite_replaces_whole_store_and_leaves_no_temp_folders(tmp_path):
    store = DemoStore(tmp_path)
    store.write(SPEC, fake_episodes(3, seed=0), attempted=3)
    new = fake_episodes(3, seed=1)
    store.write(SPEC, new, attempted=4)
    np.testing.assert_array_equal(store.load(SPEC).episode(0)[0], new[0].frames)
    assert sorted(p.name for p in (tmp_path / "reach-v3").iterdir()) == [SPEC.key()]


# -- checksums ---------------------------------------------------------------------------------


def test_truncated_file_is_detected(tmp_path):
    store = DemoStore(tmp_path)
    store.write(SPEC, fake_episodes(3), attempted=3)
    f = store.path(SPEC) / "frames.npy"
    f.write_bytes(f.read_bytes()[:-100])
    assert not store.has(SPEC)
    with pytest.raises(CorruptStoreError, match="frames.npy") as e:
        store.load(SPEC)
    assert "\n" not in str(e.value)


def test_edited_file_is_detected(tmp_path):
    store = DemoStore(tmp_path)
    store.write(SPEC, fake_episodes(3), attempted=3)
    f = store.path(SPEC) / "actions.npy"
    data = bytearray(f.read_bytes())
    data[-1] ^= 1
    f.write_bytes(bytes(data))
    with pytest.raises(CorruptStoreError, match="actions.npy"):
        store.load(SPEC)


def test_missing_or_broken_manifest_is_corrupt(tmp_path):
    store = DemoStore(tmp_path)
    store.write(SPEC, fake_episodes(3), attempted=3)
    man = store.path(SPEC) / "manifest.json"
    man.write_text("{ not json")
    with pytest.raises(CorruptStoreError, match="manifest.json"):
        store.load(SPEC)
    man.unlink()
    with pytest.raises(CorruptStoreError, match="manifest.json"):
        store.load(SPEC)


# -- imported stores are found by task name ----------------------------------------------------


def test_imported_found_by_task_name(tmp_path):
    store = DemoStore(tmp_path)
    store.write(SPEC, fake_episodes(3), attempted=3)  # a collected store is not an import
    assert store.imported_tasks() == []
    spec = DemoSpec("my-robot-task", 2, 0, expert_version="import-x", source="imported")
    store.write(spec, fake_episodes(2), attempted=None)
    assert store.imported_tasks() == ["my-robot-task"]
    assert store.load_imported("my-robot-task").num_episodes == 2
    assert store.manifest(spec)["expert_success_rate"] is None
    with pytest.raises(MissingStoreError, match="reach-v3"):
        store.load_imported("reach-v3")


# -- split -------------------------------------------------------------------------------------


def test_split_is_fixed_disjoint_and_complete():
    train, held = split_episodes(25, 5, seed=3)
    assert len(held) == 5 and len(train) == 20
    assert sorted(np.concatenate([train, held]).tolist()) == list(range(25))
    again = split_episodes(25, 5, seed=3)
    np.testing.assert_array_equal(train, again[0])
    np.testing.assert_array_equal(held, again[1])
    assert not np.array_equal(held, split_episodes(25, 5, seed=4)[1])
    assert len(split_episodes(4, 0, 0)[1]) == 0


@pytest.mark.parametrize("n,held", [(5, 5), (5, 6), (5, -1), (0, 0)])
def test_split_rejects_impossible_requests(n, held):
    with pytest.raises(ValueError):
        split_episodes(n, held, 0)


# -- viewer ------------------------------------------------------------------------------------


def test_show_writes_a_grid(tmp_path):
    from PIL import Image

    from crilx.trajectories import Trajectories

    tr = Trajectories.from_episodes([(e.frames, e.actions) for e in fake_episodes(3)], 0)
    out = show(tr, tmp_path / "sheet.png", episodes=2, strip=4)
    with Image.open(out) as im:
        assert im.width >= 5 * 64 * 3 and im.height >= 2 * 64 * 3
        px = np.asarray(im.convert("RGB"))
    # the first frame of episode 0 appears at three times its size
    first = tr.episode(0)[0][0]
    assert any(np.array_equal(px[y : y + 192 : 3, x : x + 192 : 3], first) for y in range(40) for x in range(20))
    assert strip_indices(8, 4).tolist() == [1, 3, 5, 7] and strip_indices(1, 4).size == 0


def test_executed_moves_round_trip_beside_the_labels(tmp_path):
    store, eps = DemoStore(tmp_path), fake_episodes(3)
    noisy = [dataclasses.replace(e, moves=np.where(np.arange(e.length) % 2 == 1, 1, e.actions)) for e in eps]
    store.write(SPEC, noisy, attempted=3)
    tr = store.load(SPEC)
    np.testing.assert_array_equal(tr.moves, np.concatenate([e.moves for e in noisy]))
    np.testing.assert_array_equal(tr.actions, np.concatenate([e.actions for e in eps]))
    assert "moves.npy" in store.manifest(SPEC)["sha256"]
    (store.path(SPEC) / "moves.npy").write_bytes(b"x")
    with pytest.raises(CorruptStoreError, match="moves.npy"):
        store.load(SPEC)
