"""Where does a reset frame draw the goal and the object? Meta-World's reset writes the goal site's place (and on some
tasks the object's body) into the model after its last forward pass, so until the first step the simulator's data
holds them where an earlier placement left them, and a frame rendered at reset draws them there. Per task, over RESETS evaluation resets in a row (as a run
resets one env again and again): how far the goal site stands from this episode's goal (`_target_pos`, which
Meta-World judges success against) before a forward pass, in metres and in pixels of the 64x64 top view; the same
for the task's object (Meta-World's first `_get_pos_objects()`); and how many pixels of the reset frame change once
it is drawn after one (`data.env.forward_at_reset`). The quick preset's
frames (goal marker on).

    python experiments/ceiling/probes/reset_goal.py [RESETS]    (default 30; writes ../reset_goal.md and prints it)
"""
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from crilx.config import compose_config
from crilx.eval.success import eval_seeds
from crilx.io import atomic_write_text
from crilx.machine import describe
from crilx.report.paper import PAPER_TASKS
from crilx.sim.env import DiscreteEnv, EnvSettings
from crilx.sim.render import goal_site, project_point
from crilx.sources import env_settings_from

resets = int(sys.argv[1]) if len(sys.argv) > 1 else 30
cfg = compose_config(["preset=quick"])
settings: EnvSettings = env_settings_from(cfg.data.env)
lines = [f"Reset frames against this episode's goal, {resets} evaluation resets a task in a row, the quick preset's "
         f"frames; CPU: {describe()['cpu']}", "",
         "| task | goal site shown | stale: resets | site to the goal, median (max) m | in pixels, median (max) | "
         "object drawn to where it is, median (max) px | pixels of the reset frame redrawn, mean |",
         "| --- | --- | ---: | ---: | ---: | ---: | ---: |"]
for task in PAPER_TASKS:
    stale_env = DiscreteEnv(task, replace(settings, forward_at_reset=False))
    now_env = DiscreteEnv(task, settings)
    site = goal_site(stale_env.env.model)
    metres, pixels, redrawn, objects = [], [], [], []
    for seed in eval_seeds(cfg.eval.seed, task, resets):
        before = stale_env.reset(seed)
        after = now_env.reset(seed)
        redrawn.append(int((before != after).any(-1).sum()))
        data, model = stale_env.env.data, stale_env.env.model
        cam = stale_env.renderer.camera.fixedcamid
        o0 = project_point(model, data, cam, stale_env.object_position(), 0.0, 64)
        o1 = project_point(model, data, cam, now_env.object_position(), 0.0, 64)
        objects.append(float(np.hypot(o1[0] - o0[0], o1[1] - o0[1])))
        if site is None:
            continue
        target = np.asarray(stale_env.env._target_pos, np.float64)
        shown = np.asarray(data.site_xpos[site], np.float64)
        metres.append(float(np.linalg.norm(shown - target)))
        u0, v0, _ = project_point(model, data, cam, shown, 0.0, 64)
        u1, v1, _ = project_point(model, data, cam, target, 0.0, 64)
        pixels.append(float(np.hypot(u1 - u0, v1 - v0)))
    stale_env.close()
    now_env.close()
    o = np.asarray(objects)
    obj = f"{np.median(o):.1f} ({o.max():.1f})"
    if site is None:
        lines.append(f"| {task} | no | - | - | - | {obj} | {np.mean(redrawn):.1f} |")
        continue
    m, p = np.asarray(metres), np.asarray(pixels)
    lines.append(f"| {task} | yes | {(m > 1e-6).sum()}/{resets} | {np.median(m):.3f} ({m.max():.3f}) | "
                 f"{np.median(p):.1f} ({p.max():.1f}) | {obj} | {np.mean(redrawn):.1f} |")
    print(lines[-1], flush=True)
text = "\n".join(lines) + "\n"
atomic_write_text(Path(__file__).resolve().parent.parent / "reset_goal.md", text)
print(text)
