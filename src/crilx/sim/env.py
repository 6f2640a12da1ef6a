"""A Meta-World task seen through the paper's interface: 64x64 top-view frames and 7 discrete actions."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.sim.actions import MOVES, STOP
from crilx.sim.render import ensure_backend

FRAME_SIZE = 64
CAMERA = "topview"


@dataclass(frozen=True)
class EnvSettings:
    """Everything about the simulator that changes the recorded data (part of the demonstration cache key)."""

    settle_steps: int = 20
    frame_size: int = FRAME_SIZE
    camera: str = CAMERA
    shadows: bool = False
    reflections: bool = False


class DiscreteEnv:
    """One Meta-World v3 task with random object/goal resets, stepped with discrete unit moves.

    A move is one env step with a unit action on one axis (gripper effort 0), then
    `settle_steps` zero-action steps so that the scene comes to rest; the frame is
    rendered before every decision. `success` is Meta-World's own `info["success"]`.
    """

    def __init__(self, task: str, settings: EnvSettings = EnvSettings(), render: bool = True) -> None:
        """`render=False` skips the camera (blank frames): for expert checks that need only physics."""
        ensure_backend()
        import metaworld  # noqa: F401  (registers the envs; imports mujoco after the backend is set)
        import mujoco

        self._mujoco = mujoco
        key = f"{task}-goal-observable"
        if key not in metaworld.ALL_V3_ENVIRONMENTS_GOAL_OBSERVABLE:
            raise ValueError(f"unknown Meta-World task '{task}'")
        self.task = task
        self.settings = settings
        self.env = metaworld.ALL_V3_ENVIRONMENTS_GOAL_OBSERVABLE[key]()
        self.env._freeze_rand_vec = False
        self.env.seeded_rand_vec = True
        self.env.max_path_length = 10**9  # the discrete wrapper, not Meta-World, caps episode length
        s = settings.frame_size
        self.renderer = mujoco.Renderer(self.env.model, s, s) if render else None
        self.obs: np.ndarray | None = None
        self.info: dict = {}

    # -- simulator access for experts ----------------------------------------
    @property
    def unwrapped(self):
        return self.env

    @property
    def tcp(self) -> np.ndarray:
        """The gripper's tool-centre point, which Meta-World judges success from."""
        return np.asarray(self.env.tcp_center, np.float64)

    # -- interface -------------------------------------------------------------
    def reset(self, seed: int) -> np.ndarray:
        """Reset to the random object/goal placement drawn from `seed`; returns the first frame."""
        self.env.seed(int(seed))
        self.obs, self.info = self.env.reset()
        self.info = {"success": False}
        return self.render()

    def step(self, action: int) -> tuple[np.ndarray, bool]:
        """Apply one discrete action; returns (frame after settling, success)."""
        if action != STOP:
            move = np.zeros(4)
            move[:3] = MOVES[action]
            self._env_step(move)
            zero = np.zeros(4)
            for _ in range(self.settings.settle_steps):
                self._env_step(zero)
        return self.render(), bool(self.info.get("success", False))

    def _env_step(self, a: np.ndarray) -> None:
        self.obs, _, _, _, self.info = self.env.step(a)

    @property
    def success(self) -> bool:
        return bool(self.info.get("success", False))

    def render(self) -> np.ndarray:
        """(64, 64, 3) uint8 frame from the top-view camera (shadows and reflections as configured)."""
        if self.renderer is None:
            return np.zeros((self.settings.frame_size, self.settings.frame_size, 3), np.uint8)
        self.renderer.update_scene(self.env.data, camera=self.settings.camera)
        flags = self.renderer.scene.flags
        flags[self._mujoco.mjtRndFlag.mjRND_SHADOW] = int(self.settings.shadows)
        flags[self._mujoco.mjtRndFlag.mjRND_REFLECTION] = int(self.settings.reflections)
        return self.renderer.render().copy()

    def close(self) -> None:
        if self.renderer is not None:
            self.renderer.close()
        self.env.close()
