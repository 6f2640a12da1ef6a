"""push-v3: slide the puck to the goal with the hand at its constant effort, one axis at a time.

The gripper effort never changes within an episode (crilx.sim.grip), so an object
cannot be grasped; it is pushed instead. With the open hand (effort 0, the paper's)
the two fingers stand 10 cm apart along y: a push along x uses the narrow x-facing
edge of the +y finger, centred on the object; a push along +y uses a finger's flat
y-facing side. With the closed hand (`data.env.grip=task`) the fingers meet at the
tool-centre point and push as one 3 cm square along either axis, which forgives a
centimetre of aim where the 1 cm edge forgives a few millimetres. Every decision
re-reads the object, so the expert re-aims as the object drifts, and it travels
between push poses on paths that keep the fingers clear of the object (lifting
over it only when no flat path is free). The tool-centre point moves on a 1 cm
lattice (one unit move each), which is why aims use a tolerance a little over half
a centimetre.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.sim.actions import STOP
from crilx.sim.env import DiscreteEnv

STEP = 0.01  # mocap travel of one unit move

# each finger (claw plus pad) spans these distances from the tcp along y, and +-FINGER_HALF_X along x
FINGER_INNER_Y = 0.044
FINGER_OUTER_Y = 0.054
FINGER_HALF_X = 0.015

# y offsets from the tcp of the two finger sides that face +y, and so can push along +y
PLUS_FINGER_OUTER = FINGER_OUTER_Y  # the +y finger's far side: the object ahead of both fingers
MINUS_FINGER_INNER = -FINGER_INNER_Y  # the -y finger's inner side: the object between the fingers

# closed (effort 1), the pads stand 1.2 cm either side of the tcp and are 0.6 cm thick: one block 3 cm across in y
CLOSED_HALF_Y = 0.015


@dataclass(frozen=True)
class Hand:
    """The fingers' footprint around the tool-centre point, as the pushes use it (offsets in metres)."""

    fingers_y: tuple[tuple[float, float], ...]  # (y0, y1) of each finger from the tcp; each spans +-FINGER_HALF_X in x
    x_face_y: float  # y of the face that pushes along x, from the tcp: the tcp stands this far to the object's -y
    y_face: float  # y of the side that pushes along +y (mirrored for -y), from the tcp

    @staticmethod
    def of(effort: float, y_face: float) -> Hand:
        """The open hand pushing along y with its side `y_face`, or the closed hand, whose block has one side facing
        each way, so that `y_face` does not apply to it."""
        if effort:
            return Hand(((-CLOSED_HALF_Y, CLOSED_HALF_Y),), 0.0, CLOSED_HALF_Y)
        return Hand(((FINGER_INNER_Y, FINGER_OUTER_Y), (-FINGER_OUTER_Y, -FINGER_INNER_Y)),
                    (FINGER_INNER_Y + FINGER_OUTER_Y) / 2, y_face)


def unit_move(axis: int, sign: float) -> int:
    """The discrete action moving one unit along `axis` (0 x, 1 y, 2 z) in the direction of `sign`."""
    return 1 + 2 * axis + (0 if sign > 0 else 1)


def _finger_boxes(hand: Hand, x: float, y: float) -> list[tuple[float, float, float, float]]:
    """(x0, x1, y0, y1) of each finger for a tool-centre point at (x, y)."""
    x0, x1 = x - FINGER_HALF_X, x + FINGER_HALF_X
    return [(x0, x1, y + y0, y + y1) for y0, y1 in hand.fingers_y]


def _touches(hand: Hand, tcp: np.ndarray, obj: np.ndarray, clearance: float) -> bool:
    """Whether a finger comes within `clearance` of the object's centre (per axis) with the tcp at `tcp` (xy)."""
    return any(
        x0 < obj[0] + clearance and x1 > obj[0] - clearance and y0 < obj[1] + clearance and y1 > obj[1] - clearance
        for x0, x1, y0, y1 in _finger_boxes(hand, *tcp)
    )


def _path_hits(hand: Hand, points: list[np.ndarray], obj: np.ndarray, clearance: float) -> bool:
    """Whether the fingers touch the object at any lattice point of the path after its start.

    The tcp stands only on the 1 cm lattice of unit moves, and a finger plus the
    clearance on both sides is wider than a step, so no object is skipped over; the
    start is left out so that a path may lead away from an object being pushed.
    """
    for a, b in zip(points, points[1:], strict=False):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / STEP - 0.1)))
        if any(_touches(hand, a + (b - a) * k / n, obj, clearance) for k in range(1, n + 1)):
            return True
    return False


@dataclass(frozen=True)
class PushPose:
    """Where the tcp must stand (xy) to push the object along `axis` in direction `sign`."""

    axis: int
    sign: float
    contact: np.ndarray  # touching the object
    ready: np.ndarray  # a little behind contact, clear of the object, where the fingers are lowered


@dataclass
class SlidingPushExpert:
    """Push a resting object to a goal on the table: first along x, then along y, re-aiming every move.

    Subclasses say where the object and the goal are. An axis is pushed once its error
    exceeds `start_tol` and until it is under `done_tol`, so that a little drift on the
    other axis does not restart a push. `y_face` picks the open hand's finger side that
    pushes along +y; its mirror image pushes back along -y after an overshoot. The hand
    is the env's: open, or closed where the task's grip closes it.
    """

    version: str = "1"
    object_radius: float = 0.02
    y_face: float = PLUS_FINGER_OUTER
    push_dz: float = -0.008  # tcp height while pushing, from the object's centre (fingertips ~1 cm above the table)
    clear_dz: float = 0.04  # tcp height, from the object's centre, at which the fingers pass over it
    clearance: float = 0.024  # object half-width plus a margin, for path checks
    aim_tol: float = 0.006
    start_tol: float = 0.02
    done_tol: float = 0.008
    _axis: int | None = field(default=None, init=False, repr=False)  # the axis being pushed, kept for hysteresis

    def object_pos(self, env: DiscreteEnv) -> np.ndarray:
        raise NotImplementedError

    def goal_xy(self, env: DiscreteEnv) -> np.ndarray:
        raise NotImplementedError

    def reset(self, env: DiscreteEnv) -> None:
        self._axis = None

    def hand(self, env: DiscreteEnv) -> Hand:
        return Hand.of(env.effort, self.y_face)

    def act(self, env: DiscreteEnv, frame: np.ndarray) -> int:
        obj, goal, tcp, hand = self.object_pos(env), self.goal_xy(env), env.tcp, self.hand(env)
        pose = self._pose(hand, obj[:2], goal)
        if pose is None:
            return STOP
        push_z = obj[2] + self.push_dz
        if self._in_contact_zone(tcp, push_z, pose):
            return self._push(tcp, pose)
        return self._travel(hand, tcp, obj, push_z, pose)

    # -- where to push from ----------------------------------------------------
    def _pose(self, hand: Hand, obj: np.ndarray, goal: np.ndarray) -> PushPose | None:
        err = goal - obj
        if self._axis is not None and abs(err[self._axis]) < self.done_tol:
            self._axis = None
        if self._axis is None:
            pending = [a for a in (0, 1) if abs(err[a]) > self.start_tol]
            if not pending:
                return None
            self._axis = pending[0]
        axis = self._axis
        sign = float(np.sign(err[axis]))
        contact = obj.copy()
        if axis == 0:  # the x-facing face (the open hand's +y finger edge), centred on the object in y
            contact[0] -= sign * (self.object_radius + FINGER_HALF_X)
            contact[1] -= hand.x_face_y
        else:  # a y-facing side (the hand's `y_face`, mirrored for -y), centred on the object in x
            contact[1] -= sign * (self.object_radius + hand.y_face)
        ready = contact.copy()
        ready[axis] -= sign * (STEP + 0.005)
        return PushPose(axis, sign, contact, ready)

    # -- pushing ---------------------------------------------------------------
    def _in_contact_zone(self, tcp: np.ndarray, push_z: float, pose: PushPose) -> bool:
        """Low, roughly aligned, and not past the contact point along the push axis."""
        other = 1 - pose.axis
        behind = pose.sign * (pose.contact[pose.axis] - tcp[pose.axis]) >= -0.015
        aligned = abs(tcp[other] - pose.contact[other]) <= 0.016
        return bool(abs(tcp[2] - push_z) <= self.aim_tol and behind and aligned)

    def _push(self, tcp: np.ndarray, pose: PushPose) -> int:
        other = 1 - pose.axis
        off = pose.contact[other] - tcp[other]
        if abs(off) > self.aim_tol:
            return unit_move(other, off)
        return unit_move(pose.axis, pose.sign)

    # -- getting there -----------------------------------------------------------
    def _travel(self, hand: Hand, tcp: np.ndarray, obj: np.ndarray, push_z: float, pose: PushPose) -> int:
        here, target = tcp[:2], pose.ready
        err = target - here
        if np.all(np.abs(err) <= self.aim_tol):
            return unit_move(2, push_z - tcp[2])
        if tcp[2] >= obj[2] + self.clear_dz - self.aim_tol:  # above the object: any flat path is free
            return unit_move(0, err[0]) if abs(err[0]) > self.aim_tol else unit_move(1, err[1])
        for path in self._flat_paths(here, target):
            if not _path_hits(hand, path, obj[:2], self.clearance):
                step = path[1] - path[0]
                axis = int(np.argmax(np.abs(step)))
                return unit_move(axis, step[axis])
        return unit_move(2, 1.0)

    def _flat_paths(self, here: np.ndarray, target: np.ndarray) -> list[list[np.ndarray]]:
        """Axis-aligned paths from here to target: L-shapes, then L-shapes after backing off 1-2 cm."""
        paths: list[list[np.ndarray]] = []
        for first in (0, 1):
            corner = here.copy()
            corner[first] = target[first]
            paths.append([here, corner, target])
        for back in (STEP, 2 * STEP):
            for axis in (0, 1):
                for sign in (-1.0, 1.0):
                    start = here.copy()
                    start[axis] += sign * back
                    corner = start.copy()
                    corner[1 - axis] = target[1 - axis]
                    paths.append([here, start, corner, target])
        return [self._drop_repeats(p) for p in paths]

    def _drop_repeats(self, path: list[np.ndarray]) -> list[np.ndarray]:
        kept = [path[0]]
        for p in path[1:]:
            if np.any(np.abs(p - kept[-1]) > self.aim_tol):
                kept.append(p)
        return kept


@EXPERTS.register("push-v3")
@dataclass
class PushExpert(SlidingPushExpert):
    """The puck (a 2 cm-radius disc) to within 5 cm of the goal, which lies 10-30 cm further along +y."""

    version: str = "1"

    def object_pos(self, env: DiscreteEnv) -> np.ndarray:
        return np.asarray(env.unwrapped._get_pos_objects(), np.float64)

    def goal_xy(self, env: DiscreteEnv) -> np.ndarray:
        return np.asarray(env.unwrapped._target_pos[:2], np.float64)
