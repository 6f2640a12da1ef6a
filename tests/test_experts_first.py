"""The scripted experts of the first five tasks solve fixed resets within the paper's caps and lengths."""

from __future__ import annotations

import numpy as np
import pytest

from crilx.experts import make_expert, step_cap
from crilx.experts.base import run_expert
from crilx.experts.tasks.reach import CROSSING, ray_point
from crilx.sim.actions import STOP
from crilx.sim.env import DiscreteEnv

TASKS = ["reach-v3", "button-press-v3", "drawer-open-v3", "door-open-v3", "sweep-v3"]
SEEDS = [0, 7, 42, 1003, 1071]
# the paper's demonstrations are 23 to 124 frames long, the final stop frame included
MIN_FRAMES, MAX_FRAMES = 23, 124


@pytest.fixture(scope="module", params=TASKS)
def task_env(request):
    env = DiscreteEnv(request.param, render=False)
    yield request.param, env
    env.close()


def test_expert_solves_fixed_resets(task_env):
    task, env = task_env
    expert = make_expert(task)
    for seed in SEEDS:
        ep = run_expert(env, expert, seed)
        assert ep.success, f"{task} seed {seed} failed after {ep.length} frames"
        assert ep.actions[-1] == STOP
        assert ep.length - 1 <= step_cap(task)
        assert MIN_FRAMES <= ep.length <= MAX_FRAMES, f"{task} seed {seed}: {ep.length} frames"
        assert not np.any(ep.actions[:-1] == STOP)


@pytest.mark.parametrize("task", TASKS)
def test_expert_is_versioned(task):
    assert isinstance(make_expert(task).version, str) and make_expert(task).version


def test_reach_ray_passes_through_the_goal_and_stays_on_its_pixel():
    camera, goal = np.array([0.0, 0.5, 1.5]), np.array([0.07, 0.86, 0.12])
    assert np.allclose(ray_point(camera, goal, goal[2]), goal)
    high = ray_point(camera, goal, CROSSING)
    assert high[2] == pytest.approx(CROSSING)
    # a straight-down camera sees (x, y) / depth: the same for every point of the ray
    for p in (high, ray_point(camera, goal, 0.2)):
        assert np.allclose((p[:2] - camera[:2]) / (camera[2] - p[2]), (goal[:2] - camera[:2]) / (camera[2] - goal[2]))


def test_reach_expert_rises_once_then_never_goes_up():
    """Every decision is readable: the same rise from the start pose, then only down (the goal is below)."""
    env = DiscreteEnv("reach-v3", render=False)
    expert = make_expert("reach-v3")
    for seed in SEEDS:
        a = run_expert(env, expert, seed).actions
        first_move = int(np.argmax(a != 5))  # 5: +z
        assert first_move >= 10 and not np.any(a[first_move:] == 5), a.tolist()
    env.close()


@pytest.mark.parametrize("marker", [True, False])
def test_reach_experts_level_legs_follow_the_goal_marker(marker):
    """With the goal marker the level legs run y first, so the leg that ends beside the goal compares across a few
    pixels and the last one ends on the marker; on the paper's frames, x first (version 3's plan)."""
    from crilx.experts.tasks.reach import _camera, _goal
    from crilx.sim.env import EnvSettings

    env = DiscreteEnv("reach-v3", EnvSettings(goal_marker=marker), render=False)
    expert = make_expert("reach-v3")
    first = (3, 4) if marker else (1, 2)  # +-y, +-x
    legs_on_both_axes = 0
    for seed in range(12):
        env.reset(seed)
        offset = ray_point(_camera(env), _goal(env), CROSSING)[:2] - env.tcp[:2]
        a = run_expert(env, expert, seed).actions
        level = a[int(np.argmax(a != 5)):]
        if np.all(np.abs(offset) > 0.02):  # a leg on each axis
            legs_on_both_axes += 1
            assert level[0] in first and level[1] in first, level.tolist()
    assert legs_on_both_axes >= 4
    env.close()
