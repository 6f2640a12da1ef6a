"""Scripted experts for push, sweep-into, coffee-button, faucet-open and window-open."""

from __future__ import annotations

import numpy as np
import pytest

from crilx.experts.base import known_tasks, make_expert, run_expert, step_cap
from crilx.experts.tasks.push import FINGER_INNER_Y, FINGER_OUTER_Y, PLUS_FINGER_OUTER, Hand, PushExpert, _path_hits
from crilx.sim.actions import NAMES, STOP
from crilx.sim.env import DiscreteEnv, EnvSettings

TASKS = ["push-v3", "sweep-into-v3", "coffee-button-v3", "faucet-open-v3", "window-open-v3"]
# a few resets per task; for window-open and sweep-into, resets where a 1 cm approach
# tolerance lets the finger graze the window bar, or a plain push leaves the cube on the hole's rim
SEEDS = {"window-open-v3": [15, 16, 37, 66, 73], "sweep-into-v3": [0, 5, 11, 16, 19]}
DEFAULT_SEEDS = [0, 1, 2, 3, 4]
PAPER_LENGTHS = (23, 124)


@pytest.mark.parametrize("task", TASKS)
def test_expert_solves_fixed_resets(task: str) -> None:
    env = DiscreteEnv(task, render=False)
    expert = make_expert(task)
    try:
        for seed in SEEDS.get(task, DEFAULT_SEEDS):
            ep = run_expert(env, expert, seed)
            assert ep.success, f"{task} seed {seed}: no success in {ep.length} frames"
            assert PAPER_LENGTHS[0] <= ep.length <= PAPER_LENGTHS[1], f"{task} seed {seed}: {ep.length} frames"
            assert ep.length <= step_cap(task) + 1  # every move plus the appended stop frame
            assert ep.actions[-1] == STOP and STOP not in ep.actions[:-1]
    finally:
        env.close()


@pytest.mark.parametrize("task", ["push-v3", "sweep-into-v3", "sweep-v3"])
def test_pushing_experts_solve_fixed_resets_with_the_closed_hand(task: str) -> None:
    """grip=task closes the hand on the pushing tasks: the fingers meet at the tcp, and each expert plans its
    pushes with the one 3 cm block they make (crilx.sim.grip)."""
    env = DiscreteEnv(task, EnvSettings(grip="task"), render=False)
    expert = make_expert(task)
    try:
        for seed in SEEDS.get(task, DEFAULT_SEEDS)[:3]:
            ep = run_expert(env, expert, seed)
            assert ep.success, f"{task} seed {seed}: no success in {ep.length} frames"
            assert PAPER_LENGTHS[0] <= ep.length <= PAPER_LENGTHS[1], f"{task} seed {seed}: {ep.length} frames"
        u = env.unwrapped
        pads = [u.data.body(name).xpos[1] for name in ("leftpad", "rightpad")]
        assert abs(pads[0] - pads[1]) < 0.03, pads  # closed: open fingers stand about 9.5 cm apart
    finally:
        env.close()


def test_the_open_hand_stays_open_and_the_grip_closes_no_other_task() -> None:
    from crilx.sim.grip import effort

    assert [effort(t, "task") for t in ("push-v3", "sweep-v3", "sweep-into-v3")] == [1.0, 1.0, 1.0]
    assert effort("reach-v3", "task") == effort("drawer-open-v3", "task") == effort("push-v3", "open") == 0.0
    with pytest.raises(ValueError, match="data.env.grip=shut is unknown; allowed: open, task"):
        effort("push-v3", "shut")
    env = DiscreteEnv("push-v3", render=False)
    try:
        run_expert(env, make_expert("push-v3"), 0)
        pads = [env.unwrapped.data.body(name).xpos[1] for name in ("leftpad", "rightpad")]
        assert abs(pads[0] - pads[1]) > 0.06, pads  # open: 7-10 cm apart as the puck presses on them
    finally:
        env.close()


def test_experts_registered_with_versions() -> None:
    for task in TASKS:
        assert task in known_tasks()
        assert isinstance(make_expert(task).version, str) and make_expert(task).version


def test_expert_is_deterministic_per_seed() -> None:
    env = DiscreteEnv("coffee-button-v3", render=False)
    expert = make_expert("coffee-button-v3")
    a, b = run_expert(env, expert, 7), run_expert(env, expert, 7)
    np.testing.assert_array_equal(a.actions, b.actions)


def test_path_check_sees_a_finger_sweeping_through_the_object() -> None:
    obj = np.array([0.0, 0.7])
    y_on_object = obj[1] - (FINGER_INNER_Y + FINGER_OUTER_Y) / 2  # the +y finger level with the object
    through = [np.array([-0.1, y_on_object]), np.array([0.1, y_on_object])]
    hand = Hand.of(0.0, PLUS_FINGER_OUTER)
    assert _path_hits(hand, through, obj, clearance=0.024)
    below = [np.array([-0.1, obj[1] - 0.12]), np.array([0.1, obj[1] - 0.12])]  # both fingers pass behind it
    assert not _path_hits(hand, below, obj, clearance=0.024)
    # the closed hand has one block at the tcp: the open hand's finger line misses the object, its centre line hits
    closed = Hand.of(1.0, PLUS_FINGER_OUTER)
    assert not _path_hits(closed, through, obj, clearance=0.024)
    assert _path_hits(closed, [np.array([-0.1, obj[1]]), np.array([0.1, obj[1]])], obj, clearance=0.024)


def test_push_pose_puts_the_finger_behind_the_puck() -> None:
    expert = PushExpert()
    expert._axis = None
    obj, goal = np.array([0.05, 0.65]), np.array([-0.05, 0.85])
    hand = Hand.of(0.0, expert.y_face)
    pose = expert._pose(hand, obj, goal)
    assert pose is not None and pose.axis == 0 and pose.sign == -1.0  # x first, towards -x
    assert pose.contact[0] > obj[0] and pose.ready[0] > pose.contact[0]  # pushing from the +x side
    expert._axis = None
    pose = expert._pose(hand, np.array([-0.05, 0.65]), goal)  # x done: along +y from behind
    assert (
        pose is not None and pose.axis == 1 and pose.contact[1] + FINGER_OUTER_Y <= 0.65 - expert.object_radius + 1e-9
    )
    expert._axis = None
    pose = expert._pose(Hand.of(1.0, expert.y_face), obj, goal)  # closed: the block's face on the puck's centre line
    assert pose is not None and pose.axis == 0 and pose.contact[1] == obj[1]


@pytest.mark.parametrize("task", ["coffee-button-v3", "window-open-v3"])
def test_height_first_experts_make_every_height_move_first_and_alike(task: str) -> None:
    """The top view shows height only as the gripper's scale, so these experts change height from the fixed start
    pose, the same number of moves on every reset, before any move across the frame (experts' docstrings)."""
    env = DiscreteEnv(task, render=False)
    expert = make_expert(task)
    try:
        runs = set()
        for seed in DEFAULT_SEEDS:
            moves = [int(a) for a in run_expert(env, expert, seed).actions if a != STOP]
            height = [i for i, a in enumerate(moves) if NAMES[a] in ("+z", "-z")]
            assert height == list(range(len(height))) and height, f"{task} seed {seed}: {moves}"
            runs.add((len(height), moves[0]))
        assert len(runs) == 1, f"{task}: the height leg differs between resets: {runs}"
    finally:
        env.close()
