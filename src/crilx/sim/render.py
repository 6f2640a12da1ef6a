"""Headless rendering that picks its OpenGL backend by itself.

MuJoCo reads MUJOCO_GL once, at import, so the choice has to be made before
`mujoco` is imported anywhere: `ensure_backend()` is called by every module
that creates an env.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np

_PROBE = "import mujoco; r = mujoco.Renderer(mujoco.MjModel.from_xml_string('<mujoco/>'), 8, 8); r.render()"
_CHOSEN: str | None = None


class RenderBackendError(RuntimeError):
    pass


def _works(backend: str) -> bool:
    env = dict(os.environ, MUJOCO_GL=backend, PYOPENGL_PLATFORM=backend)
    try:
        r = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True, timeout=60)
    except subprocess.TimeoutExpired:
        return False
    return r.returncode == 0


def _has_gpu_device() -> bool:
    """EGL is only worth preferring where a GPU driver backs it; Mesa's software EGL is no faster than OSMesa."""
    import glob

    return bool(glob.glob("/dev/nvidia[0-9]*") or glob.glob("/dev/dri/renderD*"))


def _preferred() -> list[str]:
    return ["egl", "osmesa"] if _has_gpu_device() else ["osmesa", "egl"]


# Preselect (without probing) at import, so that `import mujoco` anywhere after importing crilx.sim loads
# the backend crilx will use; `ensure_backend` then probes it. A preselection inherited from a parent process
# is a guess, not the user's choice: it stays free to fall back.
_PRESELECTED = "CRILX_GL_PRESELECTED"
_USER_CHOICE = os.environ.get("MUJOCO_GL")
if _USER_CHOICE is not None and os.environ.get(_PRESELECTED) == _USER_CHOICE:
    _USER_CHOICE = None
if _USER_CHOICE is None and "mujoco" not in sys.modules:
    os.environ["MUJOCO_GL"] = os.environ["PYOPENGL_PLATFORM"] = os.environ[_PRESELECTED] = _preferred()[0]


def ensure_backend() -> str:
    """Set MUJOCO_GL to a backend that renders here: the user's choice, else EGL, else OSMesa."""
    global _CHOSEN
    if _CHOSEN is not None:
        return _CHOSEN
    checked = os.environ.get("CRILX_GL_CHECKED")
    if checked and os.environ.get("MUJOCO_GL") == checked:  # a parent process already probed it
        _CHOSEN = checked
        return checked
    wanted = _USER_CHOICE
    for backend in [wanted] if wanted else _preferred():
        if _works(backend):
            if "mujoco" in sys.modules and os.environ.get("MUJOCO_GL") != backend:
                raise RenderBackendError(
                    f"mujoco was imported before crilx chose its GL backend ({backend}): import crilx.sim.env "
                    f"first, or set MUJOCO_GL={backend}"
                )
            os.environ["MUJOCO_GL"] = os.environ["PYOPENGL_PLATFORM"] = backend
            os.environ["CRILX_GL_CHECKED"] = backend
            _CHOSEN = backend
            return backend
    if wanted:
        raise RenderBackendError(f"MUJOCO_GL={wanted} cannot render here; unset it to let crilx choose egl or osmesa")
    raise RenderBackendError(
        "no headless OpenGL backend works (tried egl, osmesa): install OSMesa with `apt-get install libosmesa6`"
    )


# The goal marker's colour: Meta-World's own goal green (drawer, door, push, window). reach's goal site is red, the
# colour of the arm that covers it, so a marker in its own colour would vanish against the gripper.
MARKER_RGB = (0, 204, 0)
OBJECT_MARKER_RGB = (30, 80, 255)  # blue: unlike the wood, the red arm and objects, the green goal and the grey base
OBJECT_MARKER_RADIUS = 0.02  # metres: the puck's radius (push, sweep-into), so the dot is about the object's size


def goal_site(model) -> int | None:
    """The id of the task's visible goal site, or None where the task shows no goal (button-press, faucet-open)."""
    import mujoco

    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "goal")
    if sid < 0 or model.site_rgba[sid][3] == 0:
        return None
    return int(sid)


def project_sphere(model, data, camera: int, site: int, size: int) -> tuple[float, float, float]:
    """Where a site's sphere lands in a `size`-pixel frame of a fixed camera: (column, row, radius) in pixels.

    Continuous pixel coordinates (pixel i spans [i, i + 1)), top row first, as `render` returns frames; the
    pinhole model of MuJoCo's camera (it looks along its frame's -z, fovy vertical). On reach's first frames,
    where nothing covers the goal, it landed within 0.2 pixel of the rendered dot's centroid (six resets, measured
    once); tests/test_render.py checks that the marker covers the rendered dot.
    """
    return project_point(model, data, camera, data.site_xpos[site], float(model.site_size[site][0]), size)


def project_point(model, data, camera: int, pos: np.ndarray, radius: float, size: int) -> tuple[float, float, float]:
    """Where a sphere of `radius` metres at world position `pos` lands in the frame: (column, row, radius) px."""
    rot = data.cam_xmat[camera].reshape(3, 3)
    p = rot.T @ (np.asarray(pos, np.float64) - data.cam_xpos[camera])
    depth = -float(p[2])
    f = (size / 2) / np.tan(np.deg2rad(float(model.cam_fovy[camera])) / 2)
    return f * p[0] / depth + size / 2, -f * p[1] / depth + size / 2, f * radius / depth


def draw_marker(frame: np.ndarray, u: float, v: float, radius: float, rgb: tuple[int, int, int] = MARKER_RGB) -> None:
    """Paint, in place, every pixel whose centre lies within `radius` of (u, v); at least the nearest one."""
    h, w = frame.shape[:2]
    cols, rows = np.arange(w) + 0.5, np.arange(h) + 0.5
    inside = (cols[None, :] - u) ** 2 + (rows[:, None] - v) ** 2 <= radius**2
    if not inside.any():
        i, j = int(np.floor(v)), int(np.floor(u))
        if 0 <= i < h and 0 <= j < w:
            inside[i, j] = True
    frame[inside] = rgb


class FrameRenderer:
    """Offscreen RGB frames of one model from one named camera, safe beside other renderers in the process.

    MuJoCo's own `Renderer` binds its offscreen framebuffer once, at creation; after
    another context in the same process is made current or freed, OSMesa draws into
    the wrong buffer and frames come back dark or torn. Binding it before every frame
    costs nothing measurable and keeps each frame right.

    `goal_marker` draws the task's goal site over everything, as a dot of the size it has where it is in view:
    on reach the gripper covers the goal for the last 12 cm of its approach, exactly where the policy decides
    where its level legs end (experiments/ceiling/), so the frame never shows the one thing the decision needs.
    `render(data, objects)` draws, before the goal, a blue dot of the puck's size at each given world position: the
    caller's (`crilx.sim.env.DiscreteEnv` passes the task's object with `object_marker`).
    """

    def __init__(self, model, size: int, camera: str, shadows: bool = False, reflections: bool = False,
                 msaa_samples: int = 0, goal_marker: bool = False) -> None:
        ensure_backend()
        import mujoco

        self._mj = mujoco
        vis = model.vis
        vis.quality.offsamples = int(msaa_samples)
        vis.global_.offwidth, vis.global_.offheight = size, size  # the buffer holds only what is read back
        self.model = model
        self.gl = mujoco.GLContext(size, size)
        self.gl.make_current()
        self.context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
        self.scene = mujoco.MjvScene(model, maxgeom=1000)
        self.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = int(shadows)
        self.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = int(reflections)
        self.option = mujoco.MjvOption()
        self.camera = mujoco.MjvCamera()
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self.camera.fixedcamid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if self.camera.fixedcamid < 0:
            raise ValueError(f"the model has no camera named '{camera}'")
        self.rect = mujoco.MjrRect(0, 0, size, size)
        self._out = np.empty((size, size, 3), np.uint8)
        self.size = size
        self._goal = goal_site(model) if goal_marker else None

    def render(self, data, objects: np.ndarray | None = None) -> np.ndarray:
        """(size, size, 3) uint8, top row first; `objects`: (k, 3) world positions to mark, or None."""
        mj = self._mj
        self.gl.make_current()
        mj.mjr_setBuffer(mj.mjtFramebuffer.mjFB_OFFSCREEN, self.context)
        mj.mjv_updateScene(self.model, data, self.option, None, self.camera, mj.mjtCatBit.mjCAT_ALL, self.scene)
        mj.mjr_render(self.rect, self.scene, self.context)
        mj.mjr_readPixels(self._out, None, self.rect, self.context)
        frame = np.flipud(self._out).copy()
        cam = self.camera.fixedcamid
        for pos in () if objects is None else objects:
            u, v, r = project_point(self.model, data, cam, pos, OBJECT_MARKER_RADIUS, self.size)
            draw_marker(frame, u, v, r, OBJECT_MARKER_RGB)
        if self._goal is not None:
            draw_marker(frame, *project_sphere(self.model, data, cam, self._goal, self.size))
        return frame

    def close(self) -> None:
        """Free this renderer's GL objects in its own context.

        `MjrContext.free` deletes its framebuffers by id in whatever context is current; freed from another
        renderer's context (as garbage collection would do it), it deletes that renderer's buffers, and its
        frames come back wrong. So the own context is made current first, and an unclosed renderer closes
        itself this way when it is collected.
        """
        if getattr(self, "gl", None) is not None:
            self.gl.make_current()
            self.context.free()
            self.gl.free()
            self.gl = None

    def __del__(self) -> None:
        self.close()
