"""Checkpoint plumbing shared by the trainable parts: their named networks, optimisers and random streams.

A part's `state_dict` is `{name: state}` over what it trains with, so that a resumed run
continues exactly; writing that mapping once keeps every part's save and load in step
(a stream saved but not restored would silently change a resumed run's draws).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import torch
from torch import nn

from crilx.train.guard import DivergenceGuard

Part = nn.Module | torch.optim.Optimizer | torch.Generator


def state_of(parts: Mapping[str, Part]) -> dict[str, Any]:
    """{name: state}: a module's or optimiser's `state_dict()`, a random stream's `get_state()`."""
    return {k: p.get_state() if isinstance(p, torch.Generator) else p.state_dict() for k, p in parts.items()}


def load_state(parts: Mapping[str, Part], state: Mapping[str, Any]) -> None:
    """The inverse of `state_of`: load each part's entry of `state` into it."""
    for k, p in parts.items():
        if isinstance(p, torch.Generator):
            p.set_state(state[k])
        else:
            p.load_state_dict(state[k])


class Checkpointed:
    """`state_dict`/`load_state_dict` of a trainable part from its `_parts()`; loading re-snapshots its guard.

    The guard's snapshot is the rollback point, so after a load it must hold the loaded weights.
    """

    guard: DivergenceGuard

    def _parts(self) -> Mapping[str, Part]:
        raise NotImplementedError

    def state_dict(self) -> dict[str, Any]:
        return state_of(self._parts())

    def load_state_dict(self, state: dict[str, Any]) -> None:
        load_state(self._parts(), state)
        self.guard.snapshot()
