"""Every trainable part fits to the same bits twice at two threads.

Why: `make run` trains at the machine's thread count (`threads=0`), and the WGAN-GP's row gathers (its task
bias and batch spread) once summed their gradients in a thread-dependent order there, so two identical runs drew
different generators. Other parts are held to the same rule, so that a new op with a thread-dependent reduction
shows here, not as figures that do not repeat."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
import torch

from crilx.bench.run import _fake
from crilx.models import FRAME_GENERATORS, PREDICTORS
from crilx.models.policy import CNNPolicy
from crilx.models.registry import TRAJECTORY_GENERATORS
from crilx.train.augment import AugmentConfig
from crilx.train.policy_trainer import PolicyTrainer

CPU = torch.device("cpu")
DATA = _fake(240)  # 10 episodes of 24 frames, two tasks
FRAMES, TASKS = np.asarray(DATA.frames), DATA.frame_task()


def _wgangp(**extra: Any) -> Any:
    gen = FRAME_GENERATORS.build("wgangp", num_tasks=2, device=CPU, seed=0, base_channels=8, z_dim=16,
                                 sample_batch=4, task_bias=True, **extra)
    gen.fit(FRAMES, TASKS, steps=12, batch_size=16)  # two generator updates: the second read a gathered gradient
    return gen.state_dict()


def _vae() -> Any:
    vae = FRAME_GENERATORS.build("vae", num_tasks=2, device=CPU, seed=0, base_channels=8, z_dim=8, sample_batch=4)
    vae.fit(FRAMES, TASKS, steps=6, batch_size=16)
    return vae.state_dict()


def _predictor() -> Any:
    pred = PREDICTORS.build("unet", num_tasks=2, num_actions=7, device=CPU, seed=0, base_channels=8, rollout_steps=2)
    pred.fit(DATA, steps=6, batch_size=8)
    return pred.state_dict()


def _mocogan() -> Any:
    moco = TRAJECTORY_GENERATORS.build("mocogan", num_tasks=2, device="cpu", seed=0, gen_base=4, critic_base=4,
                                       clip_len=13, n_critic=2, dim_content=6, dim_motion=4, task_bias=True,
                                       task_bias_modes=2)
    moco.fit(DATA, steps=4, batch_size=4)
    return moco.state_dict()


def _policy() -> Any:
    torch.manual_seed(0)  # the policy's initial weights come from the global stream
    trainer = PolicyTrainer(CNNPolicy(), 1e-3, AugmentConfig(), CPU, seed=0, weight_average=0.99)
    trainer.fit(DATA, steps=8, batch_size=16)
    return trainer.state_dict()


def _tensors(state: Any) -> list[torch.Tensor]:
    """Every tensor of a nested state, in a fixed order."""
    if isinstance(state, torch.Tensor):
        return [state.detach().clone()]
    if isinstance(state, dict):
        return [t for k in sorted(state, key=str) for t in _tensors(state[k])]
    if isinstance(state, (list, tuple)):
        return [t for v in state for t in _tensors(v)]
    return []


PARTS: dict[str, Callable[[], Any]] = {
    "wgangp, four bias images": lambda: _wgangp(task_bias_modes=4),
    "wgangp, batch spread": lambda: _wgangp(batch_std="features"),
    "vae": _vae,
    "predictor": _predictor,
    "mocogan": _mocogan,
    "policy": _policy,
}


@pytest.mark.parametrize("part", PARTS)
def test_fits_the_same_bits_twice_at_two_threads(part):
    before = torch.get_num_threads()
    torch.set_num_threads(2)
    try:
        first, second = _tensors(PARTS[part]()), _tensors(PARTS[part]())
    finally:
        torch.set_num_threads(before)
    assert first and len(first) == len(second)
    assert all(torch.equal(a, b) for a, b in zip(first, second, strict=True))
