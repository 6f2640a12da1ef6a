"""What the top-view frame shows, and that rendering stays right beside other renderers in the process."""

from __future__ import annotations

import numpy as np
import pytest

from crilx.sim.env import DiscreteEnv, EnvSettings


def _changed_pixels(a: np.ndarray, b: np.ndarray) -> int:
    return int((np.abs(a.astype(int) - b.astype(int)).sum(-1) > 30).sum())


def _hidden_site(env: DiscreteEnv, index) -> np.ndarray:
    """The frame with the given sites made transparent."""
    rgba = env.env.model.site_rgba
    old = rgba[index].copy()
    rgba[index, 3] = 0.0
    try:
        return env.render()
    finally:
        rgba[index] = old


def _hidden_geoms(env: DiscreteEnv, index) -> np.ndarray:
    """The frame with the given geoms moved to group 5, which the renderer does not draw (their
    materials, not their rgba, give most geoms their colour, so alpha cannot hide them)."""
    group = env.env.model.geom_group
    old = group[index].copy()
    group[index] = 5
    try:
        return env.render()
    finally:
        group[index] = old


@pytest.fixture(scope="module")
def push():
    env = DiscreteEnv("push-v3")
    env.reset(3)
    yield env
    env.close()


def _ids(env: DiscreteEnv, kind: str, pick) -> list[int]:
    import mujoco

    m = env.env.model
    if kind == "site":
        ids = [i for i in range(m.nsite) if pick(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_SITE, i) or "")]
    else:
        ids = [i for i in range(m.ngeom) if pick(mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, m.geom_bodyid[i]) or "")]
    return np.asarray(ids, dtype=np.int64)


def test_frame_is_64x64_rgb_and_not_blank(push):
    frame = push.render()
    assert frame.shape == (64, 64, 3) and frame.dtype == np.uint8
    assert frame.std() > 10


def test_frame_shows_the_goal(push):
    goal = _ids(push, "site", lambda n: n == "goal")
    assert len(goal), "push-v3 has a goal site"
    assert _changed_pixels(push.render(), _hidden_site(push, goal)) >= 2


def test_frame_shows_the_objects():
    env = DiscreteEnv("button-press-v3")  # push's puck starts under the gripper, hidden from the top view
    frame = env.reset(0)
    for body in ("buttonbox", "button"):
        assert _changed_pixels(frame, _hidden_geoms(env, _ids(env, "geom", lambda n, b=body: n == b))) >= 10
    env.close()


def test_frame_shows_the_arm(push):
    arm = _ids(push, "geom", lambda n: n.startswith("right_") or n in ("hand", "rightclaw", "leftclaw"))
    assert _changed_pixels(push.render(), _hidden_geoms(push, arm)) >= 100


def test_a_move_shows_in_the_frame():
    env = DiscreteEnv("reach-v3")
    before = env.reset(0)
    after, _ = env.step(1)  # +x
    assert _changed_pixels(before, after) > 0
    env.close()


def test_frames_stay_right_when_other_renderers_come_and_go():
    """Another env created and freed in the same process must not corrupt this one's frames."""
    env = DiscreteEnv("reach-v3")
    reference = env.reset(5)
    other = DiscreteEnv("button-press-v3")
    other.reset(1)
    np.testing.assert_array_equal(env.render(), reference)
    other.close()
    del other
    np.testing.assert_array_equal(env.render(), reference)
    env.close()


def test_frames_stay_right_when_an_older_env_is_dropped_without_closing():
    """An env collected unclosed frees its GL objects by id; from the live env's context it used to delete
    the live env's framebuffer, and every later frame came back wrong."""
    import gc

    older = DiscreteEnv("reach-v3")
    older.reset(0)
    older.step(1)
    env = DiscreteEnv("button-press-v3")
    reference = env.reset(4)
    del older
    gc.collect()
    np.testing.assert_array_equal(env.reset(4), reference)
    moved, _ = env.step(3)
    assert _changed_pixels(reference, moved) > 0
    env.close()


def test_physics_only_steps_leave_the_same_state_as_full_steps():
    """A move's inner steps skip Meta-World's observation and reward; the state must not notice."""

    class FullSteps(DiscreteEnv):
        def _physics_step(self, a):
            self._env_step(np.zeros(4) if a is None else a)

    fast, full = DiscreteEnv("push-v3", render=False), FullSteps("push-v3", render=False)
    fast.reset(11)
    full.reset(11)
    for action in (1, 3, 3, 6, 2, 5):
        _, s_fast = fast.step(action)
        _, s_full = full.step(action)
        assert s_fast == s_full
        np.testing.assert_array_equal(fast.env.data.qpos, full.env.data.qpos)
        np.testing.assert_array_equal(fast.env.data.qvel, full.env.data.qvel)
    np.testing.assert_array_equal(fast.tcp, full.tcp)


def test_anti_aliasing_is_a_setting_that_changes_the_frame():
    plain, smooth = DiscreteEnv("reach-v3"), DiscreteEnv("reach-v3", EnvSettings(msaa_samples=4))
    a, b = plain.reset(2), smooth.reset(2)
    assert 0 < _changed_pixels(a, b) < 64 * 64 // 4


def _marker_pixels(frame: np.ndarray) -> np.ndarray:
    from crilx.sim.render import MARKER_RGB

    return np.all(frame == np.asarray(MARKER_RGB, np.uint8), axis=-1)


def test_the_goal_marker_lands_on_the_goal_where_it_is_in_view():
    """On first frames nothing covers reach's goal: the marker must sit on the rendered dot, not beside it."""
    plain, marked = DiscreteEnv("reach-v3"), DiscreteEnv("reach-v3", EnvSettings(goal_marker=True))
    for seed in range(4):
        a, b = plain.reset(seed), marked.reset(seed)
        dot = _hidden_site(plain, [0])  # the frame without the goal site: the pixels that change are the dot
        drawn = _changed_pixels(a, dot) > 0
        mark = _marker_pixels(b)
        assert 2 <= mark.sum() <= 9
        assert (mark & drawn).sum() >= 0.75 * mark.sum()  # on the dot
        assert _changed_pixels(a, b) == mark.sum()  # and nothing else changed


def test_the_first_frame_draws_this_episodes_goal():
    """Meta-World's reset moves the goal site after its last forward pass: the reset frame must show the goal where
    this episode has it (the first step's frame, whose goal the step's forward pass placed), not an earlier one."""
    from crilx.sim.render import project_sphere

    def centre(mask):
        return np.argwhere(mask).mean(0)

    now, stale = (DiscreteEnv(t, EnvSettings(goal_marker=True, forward_at_reset=f)) for t, f in
                  (("reach-v3", True), ("reach-v3", False)))
    off = []
    for seed in range(4):  # resets in a row, as a run makes them: each one's stale goal is an earlier one's
        first = now.reset(seed)
        u, v, _ = project_sphere(now.env.model, now.env.data, now.renderer.camera.fixedcamid, now.renderer._goal, 64)
        target = np.asarray(now.env._target_pos)  # the goal Meta-World judges success against
        np.testing.assert_allclose(now.env.data.site_xpos[now.renderer._goal], target, atol=1e-9)
        assert np.abs(centre(_marker_pixels(first)) - (v, u)).max() < 1.0
        after, _ = now.step(1)  # +x: the gripper moves, the goal does not
        assert np.abs(centre(_marker_pixels(after)) - centre(_marker_pixels(first))).max() < 0.5
        off.append(np.abs(centre(_marker_pixels(stale.reset(seed))) - centre(_marker_pixels(first))).max())
    now.close()
    stale.close()
    assert max(off) > 2  # without the forward pass the reset frame draws the goal elsewhere


@pytest.mark.parametrize("task", ["drawer-open-v3", "faucet-open-v3"])
def test_the_first_frame_draws_this_episodes_object(task):
    """On drawer-open and faucet-open Meta-World's reset moves the object's body after its last forward pass too: the
    reset frame must be the frame of the scene as it stands (one more forward pass redraws nothing)."""
    import mujoco

    now, stale = DiscreteEnv(task), DiscreteEnv(task, EnvSettings(forward_at_reset=False))
    changed = []
    for seed in range(3):
        first = now.reset(seed)
        mujoco.mj_forward(now.env.model, now.env.data)
        np.testing.assert_array_equal(first, now.render())
        changed.append(_changed_pixels(stale.reset(seed), first))
    now.close()
    stale.close()
    assert max(changed) > 20  # without the forward pass the object is drawn where an earlier reset left it


def test_the_goal_marker_shows_the_goal_the_gripper_covers():
    """At the end of an expert episode the gripper sits over reach's goal: plain frames lose it, marked ones not."""
    from crilx.experts.base import make_expert, run_expert

    plain, marked = DiscreteEnv("reach-v3"), DiscreteEnv("reach-v3", EnvSettings(goal_marker=True))
    a = run_expert(plain, make_expert("reach-v3"), 3).frames[-1]
    b = run_expert(marked, make_expert("reach-v3"), 3).frames[-1]
    assert _changed_pixels(a, _hidden_site(plain, [0])) == 0  # hidden under the gripper
    assert _marker_pixels(b).sum() >= 2


def test_a_task_without_a_goal_site_has_no_marker():
    plain, marked = DiscreteEnv("button-press-v3"), DiscreteEnv("button-press-v3", EnvSettings(goal_marker=True))
    np.testing.assert_array_equal(plain.reset(1), marked.reset(1))


def _python(code: str, **env: str):
    import os
    import subprocess
    import sys

    clean = {k: v for k, v in os.environ.items() if not k.startswith(("MUJOCO_GL", "PYOPENGL", "CRILX_GL"))}
    return subprocess.run([sys.executable, "-c", code], env={**clean, **env}, capture_output=True, text=True,
                          timeout=300)


def test_mujoco_imported_after_crilx_sim_gets_the_chosen_backend():
    r = _python("from crilx.sim.env import DiscreteEnv\nimport mujoco\nprint(DiscreteEnv('reach-v3').reset(0).std() > 10)")
    assert r.returncode == 0 and r.stdout.strip() == "True", r.stderr[-2000:]


def test_mujoco_imported_first_is_a_one_line_error():
    r = _python("import mujoco\nfrom crilx.sim.env import DiscreteEnv\nDiscreteEnv('reach-v3')")
    assert r.returncode != 0
    assert "mujoco was imported before crilx chose its GL backend" in r.stderr.strip().splitlines()[-1]


def test_a_backend_that_cannot_render_is_named():
    r = _python("from crilx.sim.env import DiscreteEnv\nDiscreteEnv('reach-v3')", MUJOCO_GL="nonsense")
    assert r.returncode != 0
    assert "MUJOCO_GL=nonsense cannot render here" in r.stderr.strip().splitlines()[-1]


def test_a_parents_guess_is_not_taken_for_the_users_choice():
    """A child that inherits the preselected (unprobed) backend still probes and may fall back."""
    r = _python("import crilx.sim.render as r\nprint(r._USER_CHOICE)", MUJOCO_GL="osmesa",
                CRILX_GL_PRESELECTED="osmesa")
    assert r.returncode == 0 and r.stdout.strip() == "None", r.stderr[-2000:]


def _object_marker_pixels(frame: np.ndarray) -> np.ndarray:
    from crilx.sim.render import OBJECT_MARKER_RGB

    return np.all(frame == np.asarray(OBJECT_MARKER_RGB, np.uint8), axis=-1)


def test_the_object_marker_shows_the_puck_that_the_gripper_covers():
    """push's puck sits under the red gripper at reset; the marker draws it where it is, and moves with it."""
    from crilx.sim.render import project_point

    plain, marked = DiscreteEnv("push-v3"), DiscreteEnv("push-v3", EnvSettings(object_marker=True))
    try:
        a, b = plain.reset(3), marked.reset(3)
        assert not _object_marker_pixels(a).any()
        mark = _object_marker_pixels(b)
        assert 2 <= mark.sum() <= 40
        env = marked.unwrapped
        cam = mujoco_camera(marked)
        u, v, _ = project_point(env.model, env.data, cam, marked.object_position(), 0.02, 64)
        rows, cols = np.nonzero(mark)
        assert abs(cols.mean() + 0.5 - u) < 1.0 and abs(rows.mean() + 0.5 - v) < 1.0
        assert _changed_pixels(np.where(mark[..., None], 0, a), np.where(mark[..., None], 0, b)) == 0  # only the dot
    finally:
        plain.close()
        marked.close()


def mujoco_camera(env: DiscreteEnv) -> int:
    return env.renderer.camera.fixedcamid
