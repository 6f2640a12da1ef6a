"""Scripted discrete experts, registered by Meta-World task name.

Importing this package imports every expert module so that the registry is full;
a user adds a task by writing a module that registers an expert and importing it.
"""

from crilx.experts import tasks as _tasks  # noqa: F401,E402  (fills EXPERTS)
from crilx.experts.base import EXPERTS, STEP_CAPS, Expert, known_tasks, make_expert, step_cap

__all__ = ["EXPERTS", "STEP_CAPS", "Expert", "known_tasks", "make_expert", "step_cap"]
