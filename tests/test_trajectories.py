import numpy as np
import pytest

from crilx.trajectories import Trajectories


def _episodes():
    a = (np.full((3, 64, 64, 3), 1, np.uint8), np.array([1, 2, 0]))
    b = (np.full((2, 64, 64, 3), 2, np.uint8), np.array([3, 0]))
    return a, b


def test_join_select_and_transitions():
    a, b = _episodes()
    t = Trajectories.from_episodes([a, b], [0, 1])
    assert t.episode_ends.tolist() == [3, 5] and t.lengths.tolist() == [3, 2]
    assert t.frame_task().tolist() == [0, 0, 0, 1, 1]
    src, dst, act = t.transitions()
    assert src.tolist() == [0, 1, 3] and dst.tolist() == [1, 2, 4] and act.tolist() == [1, 2, 3]
    only_b = t.select([1])
    assert only_b.num_frames == 2 and only_b.task.tolist() == [1] and only_b.frames[0, 0, 0, 0] == 2
    both = Trajectories.concat([only_b, t.of_task(0)])
    assert both.episode_ends.tolist() == [2, 5] and both.task.tolist() == [1, 0]
    assert both.first_frames()[:, 0, 0, 0].tolist() == [2, 1]


def test_bad_shapes_are_refused():
    with pytest.raises(ValueError, match="uint8"):
        Trajectories(np.zeros((2, 32, 32, 3), np.uint8), np.zeros(2, np.int64), np.array([2]), np.array([0]))
    with pytest.raises(ValueError, match="episode_ends"):
        Trajectories(np.zeros((2, 64, 64, 3), np.uint8), np.zeros(2, np.int64), np.array([3]), np.array([0]))


def test_executed_moves_follow_every_view_and_feed_transitions():
    frames = np.zeros((5, 64, 64, 3), np.uint8)
    t = Trajectories(frames, np.array([1, 1, 0, 3, 0]), np.array([3, 5]), np.array([0, 1]),
                     moves=np.array([2, 1, 0, 4, 0]))
    assert t.transitions()[2].tolist() == [2, 1, 4]
    assert t.select([1]).moves.tolist() == [4, 0] and t.with_task(7).moves.tolist() == [2, 1, 0, 4, 0]
    plain = Trajectories(frames[:2], np.array([5, 0]), np.array([2]), np.array([2]))
    joined = Trajectories.concat([t, plain])
    assert joined.moves.tolist() == [2, 1, 0, 4, 0, 5, 0] and plain.executed.tolist() == [5, 0]
    assert Trajectories.concat([plain, plain]).moves is None


def test_head_keeps_each_episode_s_first_frames_and_their_labels():
    frames = np.arange(5, dtype=np.uint8)[:, None, None, None] * np.ones((1, 64, 64, 3), np.uint8)
    targets = np.eye(7, dtype=np.float32)[[1, 1, 0, 3, 0]]
    t = Trajectories(frames, np.array([1, 1, 0, 3, 0]), np.array([3, 5]), np.array([0, 1]),
                     moves=np.array([2, 1, 0, 4, 0]), targets=targets, replayed=True)
    two = t.head(2)
    assert two.lengths.tolist() == [2, 2] and two.frames[:, 0, 0, 0].tolist() == [0, 1, 3, 4]
    assert two.actions.tolist() == [1, 1, 3, 0] and two.moves.tolist() == [2, 1, 4, 0]
    assert two.targets.argmax(1).tolist() == [1, 1, 3, 0] and two.replayed and two.task.tolist() == [0, 1]
    assert t.head(9).lengths.tolist() == [3, 2]  # a shorter episode whole
    with pytest.raises(ValueError, match="k >= 1"):
        t.head(0)
