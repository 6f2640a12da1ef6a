"""An exponential moving average of a module's weights through one fit, which the fit ends on.

Why: at a small budget a model's last weights sit at a random point of Adam's noisy path; the average of the
path's end is steadier. The policy trainer (`train.weight_average`) and the next-frame predictor
(`predictor.weight_average`) both keep one, and both restart it at every fit.
"""

from __future__ import annotations

import torch


class WeightAverage:
    """Started from the module's weights at a fit's start; `update()` after each optimiser step moves it 1 - decay
    of the way to the new weights; `apply()` sets the module to it."""

    def __init__(self, module: torch.nn.Module, decay: float) -> None:
        self.params = list(module.parameters())
        self.decay = float(decay)
        self.average = [p.detach().clone() for p in self.params]

    @torch.no_grad()
    def update(self) -> None:
        torch._foreach_lerp_(self.average, [p.detach() for p in self.params], 1.0 - self.decay)

    @torch.no_grad()
    def apply(self) -> None:
        for p, a in zip(self.params, self.average, strict=True):
            p.copy_(a)
