"""The scripted experts of the first five tasks solve fixed resets within the paper's caps and lengths."""

from __future__ import annotations

import numpy as np
import pytest

from crilx.experts import make_expert, step_cap
from crilx.experts.base import run_expert
from crilx.experts.tasks.reach import CLEARANCE, crossing_height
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


@pytest.mark.parametrize("start, goal", [(0.15, 0.05), (0.15, 0.12), (0.15, 0.16), (0.15, 0.3), (0.15, 0.22)])
def test_reach_crossing_height_keeps_clear_of_goal(start, goal):
    cross = crossing_height(start, goal)
    assert abs(cross - goal) >= CLEARANCE - 1e-9
    # no detour when the start height is already clear
    if abs(start - goal) >= CLEARANCE:
        assert cross == start
