"""How much of the manipulated object and of the goal a 64x64 top-view frame shows, task by task.

A policy can only imitate decisions that hinge on what its frame shows. This probe replays each task's expert
and counts, on every frame it renders, the pixels that belong to the object the task moves (the body of the visible geom nearest
Meta-World's `_get_pos_objects()`: the puck, the button, the handle) and to the goal site: it renders the frame twice, once as is and once with
that body (or site) recoloured, and counts the pixels that change. "Unoccluded" is the same count on the reset
frame with the robot's geoms made transparent: the object's whole footprint at this camera and resolution.

usage: python object_pixels.py [EPISODES] [TASK ...]   (default 10 episodes, all ten tasks; prints a markdown table)
"""

from __future__ import annotations

import sys

import numpy as np


def _changed(a: np.ndarray, b: np.ndarray) -> int:
    return int((np.abs(a.astype(np.int32) - b.astype(np.int32)).sum(-1) > 30).sum())


class Painter:
    """Counts a body's or a site's visible pixels by recolouring it and diffing two renders."""

    def __init__(self, env, mujoco) -> None:
        self.env, self.m = env, env.unwrapped.model
        m = self.m
        pos = np.asarray(env.unwrapped._get_pos_objects(), np.float64).copy()[:3]
        data = env.unwrapped.data
        hand = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "hand")
        robot_root = m.body_rootid[hand]
        candidates = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] != robot_root
                      and m.geom_rgba[g, 3] > 0 and m.geom_bodyid[g] != 0]
        body = m.geom_bodyid[min(candidates, key=lambda g: float(np.linalg.norm(data.geom_xpos[g] - pos)))]
        self.body_name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, body) or f"body{body}"
        self.object_geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == body]
        self.robot_geoms = [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == robot_root]
        self.goal = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "goal")

    def object_pixels(self, frame: np.ndarray) -> int:
        m, gs = self.m, self.object_geoms
        rgba, mat = m.geom_rgba[gs].copy(), m.geom_matid[gs].copy()
        m.geom_rgba[gs], m.geom_matid[gs] = (0.0, 0.0, 1.0, 1.0), -1
        painted = self.env.render()
        m.geom_rgba[gs], m.geom_matid[gs] = rgba, mat
        return _changed(frame, painted)

    def goal_pixels(self, frame: np.ndarray) -> int:
        if self.goal < 0 or self.m.site_rgba[self.goal, 3] == 0:
            return 0
        rgba = self.m.site_rgba[self.goal].copy()
        self.m.site_rgba[self.goal] = (0.0, 0.0, 1.0, 1.0)
        painted = self.env.render()
        self.m.site_rgba[self.goal] = rgba
        return _changed(frame, painted)

    def unoccluded(self) -> int:
        m, rg = self.m, self.robot_geoms
        alpha = m.geom_rgba[rg, 3].copy()
        m.geom_rgba[rg, 3] = 0.0
        frame = self.env.render()
        count = self.object_pixels(frame)
        m.geom_rgba[rg, 3] = alpha
        return count


def probe(task: str, episodes: int) -> dict:
    from crilx.experts import make_expert, step_cap
    from crilx.sim.actions import STOP
    from crilx.sim.env import DiscreteEnv

    env, expert = DiscreteEnv(task), make_expert(task)
    mujoco = env._mujoco  # imported by the env after it has chosen the GL backend
    first, median, share_hidden, goal, unoccluded = [], [], [], [], []
    for seed in range(episodes):
        frame = env.reset(seed)
        expert.reset(env)
        painter = Painter(env, mujoco)
        unoccluded.append(painter.unoccluded())
        seen = []
        for _ in range(step_cap(task)):
            seen.append(painter.object_pixels(frame))
            if len(seen) == 1:
                goal.append(painter.goal_pixels(frame))
            action = expert.act(env, frame)
            if action == STOP:
                break
            frame, done = env.step(action)
            if done:
                seen.append(painter.object_pixels(frame))
                break
        first.append(seen[0])
        median.append(float(np.median(seen)))
        share_hidden.append(float(np.mean(np.asarray(seen) <= 1)))
    env.close()
    return {"task": task, "object": painter.body_name, "unoccluded": float(np.mean(unoccluded)),
            "first": float(np.mean(first)), "median": float(np.mean(median)),
            "hidden": float(np.mean(share_hidden)), "goal": float(np.mean(goal)), "episodes": episodes}


if __name__ == "__main__":
    from pathlib import Path

    from crilx.io import atomic_write_text
    from crilx.report.blocks import update_file
    from crilx.report.paper import PAPER_TASKS

    episodes = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    tasks = sys.argv[2:] or list(PAPER_TASKS)
    lines = ["| task | object body | object px, robot hidden | object px visible, reset frame | median px visible "
             "over a demonstration | share of frames with <= 1 px | goal px, reset frame |",
             "| --- | --- | ---: | ---: | ---: | ---: | ---: |"]
    for task in tasks:
        r = probe(task, episodes)
        lines.append(f"| {r['task']} | {r['object']} | {r['unoccluded']:.1f} | {r['first']:.1f} | {r['median']:.1f} | "
                     f"{r['hidden']:.2f} | {r['goal']:.1f} |")
        print(lines[-1], flush=True)
    table = "\n".join(lines) + "\n"
    here = Path(__file__).resolve().parent.parent
    atomic_write_text(here / "object_pixels.md", table)
    update_file(here / "README.md", "object_pixels", table)  # the README's copy is this table, never a hand copy
