"""Each replay-fidelity figure separates real frames of a task from noise and from another task."""

from __future__ import annotations

import numpy as np

from crilx.replay.fidelity import TaskProfile, action_tv, features, identifiability, kid, measure, variety
from crilx.trajectories import Trajectories


def _task_frames(colour: tuple[int, int, int], n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    frames = np.zeros((n, 64, 64, 3), np.uint8) + np.asarray(colour, np.uint8)
    for f in frames:  # a white square somewhere and a red goal at a fixed corner
        x, y = rng.integers(0, 7, 2) * 8
        f[y : y + 8, x : x + 8] = 255
        f[8:16, 8:16] = (220, 20, 20)
    return frames


def _noise(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 256, (n, 64, 64, 3), dtype=np.uint8)


def test_kid_is_small_between_real_sets_and_large_against_noise():
    a, b = features(_task_frames((30, 110, 30), 80, 0)), features(_task_frames((30, 110, 30), 80, 1))
    noise = features(_noise(80, 2))
    same, versus_noise = kid(a, b), kid(a, noise)
    assert versus_noise > 20 * max(same, 1e-6), (same, versus_noise)
    assert kid(a[:1], b) is None


def test_identifiability_tells_tasks_apart_and_rejects_noise():
    real = {0: features(_task_frames((30, 110, 30), 60, 0)), 1: features(_task_frames((30, 30, 110), 60, 1))}
    assert identifiability(features(_task_frames((30, 110, 30), 40, 5)), 0, real) > 0.9
    assert identifiability(features(_task_frames((30, 30, 110), 40, 6)), 1, real) > 0.9
    assert identifiability(features(_task_frames((30, 30, 110), 40, 7)), 0, real) < 0.1  # the other task's frames
    assert identifiability(features(_noise(40, 8)), 0, real) < 0.1 and identifiability(features(_noise(40, 9)), 1, real) < 0.1
    assert identifiability(features(_noise(40, 8)), 0, {0: real[0]}) is None  # one class: no figure


def test_variety_is_zero_for_one_frame_repeated_one_for_real_frames_and_high_for_noise():
    real = _task_frames((30, 110, 30), 20, 0)
    assert variety(np.repeat(real[:1], 20, axis=0), real) == 0.0  # a generator that draws the mean scene
    assert 0.7 < variety(_task_frames((30, 110, 30), 20, 1), real) < 1.4
    assert variety(_noise(20, 2), real) > 2
    assert variety(real[:1], real) is None and variety(real, np.repeat(real[:1], 5, axis=0)) is None


def test_action_tv_is_zero_for_the_same_histogram_and_large_for_a_skewed_one():
    real = [1, 20, 0, 30, 0, 5, 4]
    assert action_tv([2, 40, 0, 60, 0, 10, 8], real) == 0.0
    assert action_tv([0, 0, 0, 0, 0, 100, 0], real) > 0.8
    assert action_tv([0] * 7, real) is None


def test_measure_reports_every_figure_per_earlier_task():
    real_frames = _task_frames((30, 110, 30), 40, 0)
    actions = np.r_[np.full(19, 3), 0, np.full(19, 3), 0]
    real = Trajectories(real_frames, actions, np.array([20, 40]), np.zeros(2, np.int64))
    good = Trajectories(_task_frames((30, 110, 30), 40, 3), actions, np.array([20, 40]), np.zeros(2, np.int64),
                        replayed=True)
    bad = Trajectories(_noise(40, 4), np.full(40, 5), np.array([20, 40]), np.zeros(2, np.int64), replayed=True)
    heldout = {0: real}
    profiles = {0: TaskProfile.of(real)}
    g, b = measure(good, heldout, profiles)["0"], measure(bad, heldout, profiles)["0"]
    assert g["kid"] < b["kid"] and g["action_tv"] == 0.0 and b["action_tv"] == 1.0
    assert g["variety"] is not None and b["variety"] is not None and b["variety"] > g["variety"]
    assert g["stop_rate"] == 1.0 and b["stop_rate"] == 0.0 and g["length_mean"] == g["real_length_mean"] == 20
