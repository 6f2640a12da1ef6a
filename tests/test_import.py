"""Bring-your-own demonstrations: both layouts, every malformed shape, and nothing half-imported."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from crilx.data.importers import DemoImportError, import_source
from crilx.data.store import DemoStore
from crilx.sim.actions import from_move

MOVES = np.array([[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, 0.3, 0], [-0.2, 0.9, 0, 0], [0, 0, 0, 0]], np.float64)


def make_rollouts(root: Path, lengths=(5, 3), size=64) -> list[np.ndarray]:
    """Writes rollout0.., returns each episode's frames; rollout numbers > 9 check numeric sorting."""
    rng = np.random.default_rng(0)
    frames_of = []
    names = [f"rollout{k}" for k in (2, 10)][: len(lengths)]
    for name, length in zip(names, lengths, strict=True):
        d = root / name
        d.mkdir(parents=True)
        frames = rng.integers(0, 256, (length, size, size, 3), dtype=np.uint8)
        for i, f in enumerate(frames):
            Image.fromarray(f).save(d / f"{i}.png")
        np.save(d / "actions.npy", MOVES[-length:])
        frames_of.append(frames)
    (root / "notes.txt").write_text("ignored")
    return frames_of


def store_is_empty(store: DemoStore) -> bool:
    return not store.root.exists() or not any(p for p in store.root.rglob("*") if p.is_dir() or p.suffix != ".lock")


def test_import_rollout_folders(tmp_path):
    src = tmp_path / "src"
    frames = make_rollouts(src)
    store = DemoStore(tmp_path / "store")
    spec = import_source(src, "real-reach", store)
    assert spec.source == "imported" and spec.episodes == 2
    tr = store.load_imported("real-reach")
    assert store.imported_tasks() == ["real-reach"]
    np.testing.assert_array_equal(tr.episode(0)[0], frames[0])  # rollout2 before rollout10
    np.testing.assert_array_equal(tr.episode(1)[0], frames[1])
    assert tr.episode(0)[1].tolist() == [from_move(m) for m in MOVES] == [1, 4, 5, 3, 0]
    assert str(src.resolve()) == store.manifest(spec)["imported_from"]


def test_import_npz_and_reimport_replaces(tmp_path):
    rng = np.random.default_rng(1)
    frames = rng.integers(0, 256, (7, 64, 64, 3), dtype=np.uint8)
    src = tmp_path / "demos.npz"
    np.savez(src, frames=frames, actions=np.array([1, 2, 0, 3, 4, 5, 0]), episode_ends=np.array([3, 7]))
    store = DemoStore(tmp_path / "store")
    first = import_source(src, "t", store)
    tr = store.load_imported("t")
    assert tr.lengths.tolist() == [3, 4]
    np.testing.assert_array_equal(tr.frames, frames)
    np.savez(src, frames=frames[:3], actions=np.array([1, 2, 0]), episode_ends=np.array([3]))
    second = import_source(src, "t", store)
    assert second.key() != first.key()
    assert store.load_imported("t").num_episodes == 1
    assert not store.path(first).exists()  # the earlier import is gone, not left beside the new one


def _bad_rollouts(kind: str, src: Path) -> str:
    make_rollouts(src)
    d = src / "rollout2"
    if kind == "missing_actions":
        (d / "actions.npy").unlink()
        return "rollout2/actions.npy"
    if kind == "frame_size":
        Image.fromarray(np.zeros((128, 128, 3), np.uint8)).save(d / "1.png")
        return "rollout2/1.png"
    if kind == "count_mismatch":
        np.save(d / "actions.npy", MOVES[:4])
        return "rollout2/actions.npy"
    if kind == "missing_frame":
        (d / "3.png").unlink()
        return "rollout2/3.png"
    if kind == "grey_frame":
        Image.fromarray(np.zeros((64, 64), np.uint8)).save(d / "0.png")
        return "rollout2/0.png"
    if kind == "moves_shape":
        np.save(d / "actions.npy", np.zeros(5))
        return "rollout2/actions.npy"
    if kind == "no_rollouts":
        for p in sorted(src.rglob("*"), reverse=True):
            p.rmdir() if p.is_dir() else p.unlink()
        return "src"
    raise AssertionError(kind)


@pytest.mark.parametrize(
    "kind",
    ["missing_actions", "frame_size", "count_mismatch", "missing_frame", "grey_frame", "moves_shape", "no_rollouts"],
)
def test_bad_rollout_folder_names_the_file_and_imports_nothing(tmp_path, kind):
    src = tmp_path / "src"
    offending = _bad_rollouts(kind, src)
    store = DemoStore(tmp_path / "store")
    with pytest.raises(DemoImportError) as e:
        import_source(src, "t", store)
    msg = str(e.value)
    assert offending in msg and "\n" not in msg
    assert store_is_empty(store) and store.imported_tasks() == []


GOOD = {
    "frames": np.zeros((5, 64, 64, 3), np.uint8),
    "actions": np.array([1, 0, 2, 3, 0]),
    "episode_ends": np.array([2, 5]),
}


@pytest.mark.parametrize(
    "change,match",
    [
        ({"episode_ends": np.array([3, 3, 5])}, "strictly increasing"),
        ({"episode_ends": np.array([4, 2])}, "strictly increasing"),
        ({"episode_ends": np.array([2, 4])}, "end at 5"),
        ({"episode_ends": None}, "missing array"),
        ({"actions": np.array([1, 0, 2, 0])}, "actions"),
        ({"actions": np.array([1, 0, 9, 3, 0])}, "0..6"),
        ({"frames": np.zeros((5, 32, 32, 3), np.uint8)}, "frames"),
        ({"frames": np.zeros((5, 64, 64, 3), np.float32)}, "uint8"),
    ],
)
def test_bad_npz_names_the_file_and_imports_nothing(tmp_path, change, match):
    arrays = {k: v for k, v in {**GOOD, **change}.items() if v is not None}
    src = tmp_path / "bad.npz"
    np.savez(src, **arrays)
    store = DemoStore(tmp_path / "store")
    with pytest.raises(DemoImportError, match=match) as e:
        import_source(src, "t", store)
    assert "bad.npz" in str(e.value) and "\n" not in str(e.value)
    assert store_is_empty(store)


def test_unreadable_or_unknown_sources(tmp_path):
    store = DemoStore(tmp_path / "store")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(DemoImportError, match="junk.npz"):
        import_source(tmp_path / "junk.npz", "t", store)
    with pytest.raises(DemoImportError, match="no such"):
        import_source(tmp_path / "absent", "t", store)
    (tmp_path / "x.csv").write_text("1,2")
    with pytest.raises(DemoImportError, match="x.csv"):
        import_source(tmp_path / "x.csv", "t", store)
    with pytest.raises(DemoImportError, match="task name"):
        import_source(tmp_path / "x.csv", "../up", store)
