"""Headless rendering that picks its OpenGL backend by itself.

MuJoCo reads MUJOCO_GL once, at import, so the choice has to be made before
`mujoco` is imported anywhere: `ensure_backend()` is called by every module
that creates an env.
"""

from __future__ import annotations

import os
import subprocess
import sys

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


def ensure_backend() -> str:
    """Set MUJOCO_GL to a backend that renders here: the user's choice, else EGL, else OSMesa."""
    global _CHOSEN
    if _CHOSEN is not None:
        return _CHOSEN
    wanted = os.environ.get("MUJOCO_GL")
    if wanted and os.environ.get("CRILX_GL_CHECKED") == wanted:  # a parent process already probed it
        _CHOSEN = wanted
        return wanted
    candidates = [wanted] if wanted else (["egl", "osmesa"] if _has_gpu_device() else ["osmesa", "egl"])
    for backend in candidates:
        if _works(backend):
            os.environ["MUJOCO_GL"] = backend
            os.environ["PYOPENGL_PLATFORM"] = backend
            os.environ["CRILX_GL_CHECKED"] = backend
            _CHOSEN = backend
            return backend
    if wanted:
        raise RenderBackendError(f"MUJOCO_GL={wanted} cannot render here; unset it to let crilx choose egl or osmesa")
    raise RenderBackendError(
        "no headless OpenGL backend works (tried egl, osmesa): install OSMesa with `apt-get install libosmesa6`"
    )
