"""Training helpers shared by every model's loop."""

from crilx.train.guard import DivergenceError, DivergenceGuard, Recovery

__all__ = ["DivergenceError", "DivergenceGuard", "Recovery"]
