"""Where the time of a closed-loop move goes, and whether any of the frame's cost can be cut without changing it.

Evaluation is most of the ten-task runs' overhead (`../budget.md`), and a move is a render, 21 env steps of
physics and one policy forward. This probe times the three on one task, counts what the frame draws, checks whether
any drawn geom ever leaves the camera's frustum (such a geom could be dropped with the pixels unchanged), and
checks whether switching MuJoCo's skybox off changes any frame of the ten tasks.

    cd experiments/ten/probes && python render_cost.py        # -> render_cost.json
"""

from __future__ import annotations

import json
import os
import time

import numpy as np
import torch
from omegaconf import OmegaConf

from crilx.config import CONF_DIR
from crilx.io import atomic_write_text
from crilx.machine import describe
from crilx.sim.env import DiscreteEnv

TASKS = list(OmegaConf.load(CONF_DIR / "task_sequence" / "metaworld10.yaml").tasks)  # the paper's order


def _ms(fn, n: int) -> float:
    for _ in range(3):
        fn()
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e3


def _outside_frustum(env: DiscreteEnv) -> set[int]:
    """Geoms whose bounding sphere lies wholly outside the (square) camera's view volume."""
    m, d = env.env.model, env.env.data
    cam = env.renderer.camera.fixedcamid
    pos, rot = d.cam_xpos[cam], d.cam_xmat[cam].reshape(3, 3)
    t = np.tan(np.deg2rad(m.cam_fovy[cam]) / 2)
    norm = np.sqrt(1 + t * t)
    out = set()
    for g in range(m.ngeom):
        x, y, z = rot.T @ (d.geom_xpos[g] - pos)
        depth, rad = -z, m.geom_rbound[g]
        if depth < -rad or max(x - t * depth, -x - t * depth, y - t * depth, -y - t * depth) / norm > rad:
            out.add(g)
    return out


def timing_and_geometry(task: str = "door-open-v3") -> dict:
    import mujoco

    from crilx.models.policy import POLICIES

    torch.set_num_threads(1)
    env = DiscreteEnv(task)
    env.reset(0)
    rng = np.random.default_rng(0)
    render_ms = _ms(env.render, 100)
    blind = DiscreteEnv(task, render=False)  # the same moves with blank frames: physics alone
    blind.reset(0)
    physics_ms = _ms(lambda: blind.step(int(rng.integers(0, 6))), 100)
    blind.close()
    policy = POLICIES.build("cnn").eval()
    with torch.inference_mode():
        fwd = {b: _ms(lambda b=b: policy(torch.rand(b, 3, 64, 64)), 30) / b for b in (1, 30)}
    m, r = env.env.model, env.renderer
    mujoco.mjv_updateScene(m, env.env.data, r.option, None, r.camera, mujoco.mjtCatBit.mjCAT_ALL, r.scene)
    drawn = {r.scene.geoms[i].objid for i in range(r.scene.ngeom) if r.scene.geoms[i].objtype == mujoco.mjtObj.mjOBJ_GEOM}

    def faces(g: int) -> int:
        return int(m.mesh_facenum[m.geom_dataid[g]]) if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH else 0

    always_out, states = set(drawn), 0
    for seed in range(5):
        env.reset(seed)
        for _ in range(40):
            always_out &= _outside_frustum(env)
            env.step(int(rng.integers(0, 6)))
            states += 1
    env.close()
    return {"task": task, "render_ms": render_ms, "physics_ms_per_move": physics_ms,
            "policy_forward_ms": {str(b): v for b, v in fwd.items()}, "drawn_geoms": len(drawn),
            "drawn_mesh_faces": sum(faces(g) for g in drawn), "states_checked": states,
            "geoms_always_outside_frustum": len(always_out),
            "faces_always_outside_frustum": sum(faces(g) for g in always_out)}


def skybox(resets: int = 4, moves: int = 30) -> dict:
    """Frames with and without the skybox, on every task; and the render time of each, in blocks."""
    import mujoco

    flag = mujoco.mjtRndFlag.mjRND_SKYBOX
    differing, frames = {}, 0
    for task in TASKS:
        env = DiscreteEnv(task)
        flags, rng, n = env.renderer.scene.flags, np.random.default_rng(1), 0
        for s in range(resets):
            env.reset(100 + s)
            for _ in range(moves):
                flags[flag] = 1
                a = env.render()
                flags[flag] = 0
                b = env.render()
                n += int((a != b).any())
                frames += 1
                env.step(int(rng.integers(0, 6)))
        flags[flag] = 1
        differing[task] = n
        env.close()
    env = DiscreteEnv("door-open-v3")
    env.reset(0)
    flags, on, off = env.renderer.scene.flags, [], []
    for _ in range(4):
        flags[flag] = 1
        on.append(_ms(env.render, 60))
        flags[flag] = 0
        off.append(_ms(env.render, 60))
    env.close()
    return {"frames_compared": frames, "frames_differing": differing, "render_ms_skybox_on": float(np.median(on)),
            "render_ms_skybox_off": float(np.median(off))}


def main() -> None:
    out = {**describe(), "gl": os.environ.get("MUJOCO_GL"), **timing_and_geometry(), "skybox": skybox()}
    atomic_write_text("render_cost.json", json.dumps(out, indent=1) + "\n")
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
