"""Image models (frame generators, next-frame predictor); importing the package fills their registries."""

from crilx.models import mocogan, predictor, vae, wgangp  # noqa: F401  (register their components)
from crilx.models.registry import (
    FRAME_GENERATORS,
    PREDICTORS,
    TRAJECTORY_GENERATORS,
    FrameGenerator,
    NextFramePredictor,
    TrajectoryGenerator,
)

__all__ = ["FRAME_GENERATORS", "PREDICTORS", "TRAJECTORY_GENERATORS", "FrameGenerator", "NextFramePredictor", "TrajectoryGenerator"]
