"""A Meta-World task seen through the paper's interface: 64x64 top-view frames and 7 discrete actions."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.sim.actions import MOVES, STOP
from crilx.sim.grip import effort
from crilx.sim.render import FrameRenderer, ensure_backend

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
    msaa_samples: int = 0  # multisample anti-aliasing costs 2.4x render time under OSMesa; the goal stays visible without
    goal_marker: bool = False  # the goal site drawn over the arm that hides it (crilx.sim.render.FrameRenderer)
    object_marker: bool = False  # the task's object (Meta-World's first `_get_pos_objects`) drawn as a blue dot over
                                 # the arm that hides it: the puck of push, sweep and sweep-into is 0-3 pixels in view
    forward_at_reset: bool = True  # recompute the scene's positions after Meta-World's reset, which places the goal
                                   # site (and the drawer, window and faucet bodies) after its last forward pass:
                                   # without it the first frame of every episode draws them where an earlier placement
                                   # left them, 3-4 px (up to 10) from where they are (experiments/ceiling/reset_goal.md);
                                   # false: the data recorded before this setting existed
    grip: str = "open"  # the gripper effort every episode holds (crilx.sim.grip): open on every task (the paper's), or
                        # task: closed on push, sweep and sweep-into, whose objects a closed hand pushes as one face


class DiscreteEnv:
    """One Meta-World v3 task with random object/goal resets, stepped with discrete unit moves.

    A move is one env step with a unit action on one axis (the task's constant gripper effort), then
    `settle_steps` zero-action steps so that the scene comes to rest; the frame is
    rendered before every decision. `success` is Meta-World's own `info["success"]`.

    Only the last of a move's env steps goes through Meta-World's full `step`: the
    others run its physics alone (`_physics_step`), skipping the observation and reward
    it would compute and throw away (0.47 of the 0.64 ms an env step took, measured on
    reach). The state they leave is the same to the bit, so the recorded data does not
    change.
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
        self.renderer = (
            FrameRenderer(self.env.model, s, settings.camera, settings.shadows, settings.reflections,
                          settings.msaa_samples, settings.goal_marker)
            if render else None
        )
        self.effort = effort(task, settings.grip)  # raises on an unknown grip before any work
        self._rest = np.array([0.0, 0.0, 0.0, self.effort])  # a settle step: no move, the fingers held as they are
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
        if self.settings.forward_at_reset:
            # Meta-World's reset writes the goal site's place (and, on drawer-open, window-open and faucet-open, the
            # object's body) into the model after its last forward pass, so until the first step the data holds them
            # where an earlier placement left them; a forward pass recomputes them and moves nothing (on the quick
            # tasks the experts' moves stayed the same and later frames differ from the old data in a few pixels)
            self._mujoco.mj_forward(self.env.model, self.env.data)
        self.info = {"success": False}
        return self.render()

    def step(self, action: int) -> tuple[np.ndarray, bool]:
        """Apply one discrete action; returns (frame after settling, success)."""
        if action != STOP:
            move = self._rest.copy()
            move[:3] = MOVES[action]
            if self.settings.settle_steps == 0:
                self._env_step(move)
            else:
                self._physics_step(move)
                for _ in range(self.settings.settle_steps - 1):
                    self._physics_step(None)
                self._env_step(self._rest)
        return self.render(), bool(self.info.get("success", False))

    def _env_step(self, a: np.ndarray) -> None:
        self.obs, _, _, _, self.info = self.env.step(a)

    def _physics_step(self, a: np.ndarray | None) -> None:
        """Meta-World's `step` up to and including the simulation, without its observation and reward.

        `a=None` is a settle step (zero action): the mocap target it would set is where the
        move's step already put it (kinematic, clipped once). The goal-site position that
        `step` writes is recomputed by `mj_forward`, so it is skipped for every step.
        The fingers get the task's constant effort, as Meta-World's `step` gives them `a[3]`.
        """
        env = self.env
        if a is not None:
            env.set_xyz_action(a[:3])
        env.do_simulation([self.effort, -self.effort], n_frames=env.frame_skip)
        env.curr_path_length += 1
        if not env._did_see_sim_exception:
            self._mujoco.mj_forward(env.model, env.data)

    @property
    def success(self) -> bool:
        return bool(self.info.get("success", False))

    def render(self) -> np.ndarray:
        """(64, 64, 3) uint8 frame from the top-view camera (shadows and reflections as configured)."""
        if self.renderer is None:
            return np.zeros((self.settings.frame_size, self.settings.frame_size, 3), np.uint8)
        objects = self.object_position()[None] if self.settings.object_marker else None
        return self.renderer.render(self.env.data, objects)

    def object_position(self) -> np.ndarray:
        """(3,) where the task's object is: the first of Meta-World's own `_get_pos_objects()` (the puck, the
        button, the handle; reach's idle puck)."""
        return np.asarray(self.env._get_pos_objects(), np.float64)[:3]

    def close(self) -> None:
        if self.renderer is not None:
            self.renderer.close()
        self.env.close()
