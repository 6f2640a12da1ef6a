"""What one closed-loop move of the evaluation costs, part by part: the policy's decision on the frame (batch 1),
the move's physics (one unit move and its 20 settle steps) and the frame rendered after it, on each quick task,
one thread; then the same render with the scene's meshes hidden (the arm, its pedestal, the table top, a task's
objects), which says what the render's time is made of.

    python experiments/quick_replay/probes/move_cost.py        (output: move_cost.txt)

Why: closed-loop evaluation is about a fifth of a sweep's run-minutes (`../fit_cache/NOTES.md`), and which of the
three parts it spends is what decides whether anything but fewer episodes can shorten it. The moves are the
expert's, so the episodes pass where the evaluated policies pass; the hidden-mesh render is timed on the same
states (its frames differ: it is only a measurement)."""
import time

import numpy as np
import torch

from crilx.experts import make_expert
from crilx.frames import uint8_to_float
from crilx.machine import describe
from crilx.models.policy import POLICIES
from crilx.sim.actions import STOP
from crilx.sim.env import DiscreteEnv, EnvSettings

TASKS = ("reach-v3", "button-press-v3", "drawer-open-v3")
EPISODES = 3


def scene_meshes(model) -> list[int]:
    """The visible geoms drawn from meshes on bodies (not the world's): the Sawyer arm and its pedestal (about
    66,000 triangles in every task), the table top and the task's object meshes."""
    import mujoco

    return [g for g in range(model.ngeom) if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH
            and model.geom_group[g] == 1 and model.geom_rgba[g, 3] > 0 and model.geom_bodyid[g] > 0]


def time_task(task: str, policy: torch.nn.Module) -> dict[str, float]:
    env = DiscreteEnv(task, EnvSettings(goal_marker=True))
    expert = make_expert(task)
    model = env.env.model
    meshes = scene_meshes(model)
    faces = int(sum(model.mesh_facenum[model.geom_dataid[g]] for g in meshes))
    t = {"policy": 0.0, "physics": 0.0, "render": 0.0, "render_no_meshes": 0.0}
    moves = 0
    for ep in range(EPISODES):
        frame = env.reset(ep)
        expert.reset(env)
        for _ in range(200):
            t0 = time.perf_counter()
            with torch.inference_mode():
                int(policy(uint8_to_float(torch.from_numpy(np.ascontiguousarray(frame))[None]))[0].argmax())
            t1 = time.perf_counter()
            a = int(expert.act(env, frame))
            if a == STOP:
                break
            t2 = time.perf_counter()
            frame, success = env.step(a)  # physics, then the frame after it
            t3 = time.perf_counter()
            frame = env.render()
            t4 = time.perf_counter()
            rgba = model.geom_rgba[meshes, 3].copy()
            model.geom_rgba[meshes, 3] = 0.0
            t5 = time.perf_counter()
            env.render()
            t6 = time.perf_counter()
            model.geom_rgba[meshes, 3] = rgba
            t["policy"] += t1 - t0
            t["render"] += t4 - t3
            t["physics"] += (t3 - t2) - (t4 - t3)  # env.step renders once: its time less one render's
            t["render_no_meshes"] += t6 - t5
            moves += 1
            if success:
                break
    env.close()
    out = {k: 1e3 * v / moves for k, v in t.items()}
    out.update(moves=moves, mesh_faces=faces)
    return out


if __name__ == "__main__":
    torch.set_num_threads(1)
    policy = POLICIES.build("cnn").eval()
    cpu = describe()
    print(f"# {cpu['cpu']} ({', '.join(cpu['isa'])}), one thread; ms a move, mean over {EPISODES} expert episodes")
    print("task | moves | policy | physics | render | render without the meshes | their triangles")
    for task in TASKS:
        r = time_task(task, policy)
        print(f"{task} | {r['moves']} | {r['policy']:.2f} | {r['physics']:.2f} | {r['render']:.2f} | "
              f"{r['render_no_meshes']:.2f} | {r['mesh_faces']:,}")
