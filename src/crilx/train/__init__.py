"""Training helpers shared by every model's loop."""

from crilx.train.fit_loop import FitLoop
from crilx.train.guard import DivergenceError, DivergenceGuard, Recovery
from crilx.train.progress import progress_bar

__all__ = ["DivergenceError", "DivergenceGuard", "FitLoop", "Recovery", "progress_bar"]
