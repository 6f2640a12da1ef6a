"""How each task's gripper is held: the paper's action space moves the hand and never the fingers.

The seven discrete actions leave the gripper effort at one constant for the whole episode. With
effort 0 (open) the two fingers stand 9-10 cm apart along y, and an object pushed along x meets the
1 cm-wide end of one finger: on sweep-v3 a push started 1 cm off the cube's centre line fails on 20
resets of 20 even while it follows the cube's drift, so the expert must aim and track to a few
millimetres, a third of a 1.9 cm pixel (experiments/ceiling/probes/push_aim.py, in
experiments/ceiling/README.md, "A closed hand for the pushing tasks"). With effort 1 the fingers close
to +-1.2 cm of the tool-centre point and push as one 3 cm face on either axis, which succeeds on 20 of
20 from anywhere within a centimetre-wide window. `grip=task` closes the hand on the three tasks that
only push a small object; every other task keeps it open (drawer, door, window and faucet are hooked
or pushed between or by the open fingers). `grip=open` is the data as recorded before the setting existed.
"""

from __future__ import annotations

GRIPS = ("open", "task")

CLOSED_TASKS = frozenset({"push-v3", "sweep-v3", "sweep-into-v3"})

CLOSED = 1.0
OPEN = 0.0


def check(grip: str) -> None:
    """Refuse an unknown setting in one line (the config check and the env both ask here)."""
    if grip not in GRIPS:
        raise ValueError(f"data.env.grip={grip} is unknown; allowed: {', '.join(GRIPS)}")


def effort(task: str, grip: str) -> float:
    """The constant gripper effort of `task`'s episodes under the setting `grip`."""
    check(grip)
    return CLOSED if grip == "task" and task in CLOSED_TASKS else OPEN
