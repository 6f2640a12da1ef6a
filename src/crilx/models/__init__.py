"""Image models (frame generators, next-frame predictor); importing the package fills their registries."""

from crilx.models import mocogan, predictor, vae, wgangp  # noqa: F401  (register their components)
from crilx.models.registry import GENERATORS, PREDICTORS, FrameGenerator, NextFramePredictor

__all__ = ["GENERATORS", "PREDICTORS", "FrameGenerator", "NextFramePredictor"]
