"""The divergence guard rolls back on NaN, halves the learning rate, and gives up after bounded retries."""

import math

import pytest
import torch
from torch import nn

from crilx.train.guard import DivergenceError, DivergenceGuard


def _setup(snapshot_every: int = 2, max_retries: int = 3):
    torch.manual_seed(0)
    model = nn.Linear(4, 1)
    opt = torch.optim.Adam(model.parameters(), lr=0.1)
    guard = DivergenceGuard("toy", [model], [opt], snapshot_every=snapshot_every, max_retries=max_retries)
    return model, opt, guard


def _train_step(model, opt, guard, x, step) -> bool:
    loss = model(x).pow(2).mean()
    if not guard.check(loss, step):
        return False
    opt.zero_grad()
    loss.backward()
    opt.step()
    guard.step_done(step)
    return True


def test_nan_batch_is_skipped_and_training_recovers():
    model, opt, guard = _setup(snapshot_every=2)
    x = torch.randn(8, 4)
    for step in range(4):  # a snapshot after steps 1 and 3
        assert _train_step(model, opt, guard, x, step)
    good = {k: v.clone() for k, v in model.state_dict().items()}
    assert _train_step(model, opt, guard, x, 4)  # moves past the snapshot
    bad = x.clone()
    bad[0, 0] = float("nan")
    assert not _train_step(model, opt, guard, bad, 5)
    for k, v in model.state_dict().items():
        assert torch.equal(v, good[k]), "weights must return to the last snapshot"
    assert opt.param_groups[0]["lr"] == pytest.approx(0.05)
    assert len(guard.recoveries) == 1 and guard.recoveries[0].step == 5
    for step in range(6, 12):
        assert _train_step(model, opt, guard, x, step)
    assert all(torch.isfinite(p).all() for p in model.parameters())
    assert guard.retries == 0, "a new snapshot after recovery resets the retry count"
    assert opt.param_groups[0]["lr"] == pytest.approx(0.05), "a lowered learning rate stays lowered"


def test_nan_injected_by_hook_rolls_back_weights_that_went_bad():
    model, opt, guard = _setup(snapshot_every=1)
    x = torch.randn(8, 4)
    assert _train_step(model, opt, guard, x, 0)
    good = {k: v.clone() for k, v in model.state_dict().items()}
    # the hook poisons the gradient; the loss itself is finite, so only the weights show it, after the step
    handle = model.weight.register_hook(lambda g: torch.full_like(g, math.nan))
    _train_step(model, opt, guard, x, 1)
    handle.remove()
    for k, v in model.state_dict().items():
        assert torch.equal(v, good[k])
    assert len(guard.recoveries) == 1 and guard.recoveries[0].reason == "non-finite weights"


def test_persistent_nan_raises_naming_model_and_step():
    model, opt, guard = _setup(max_retries=3)
    nan = torch.full((8, 4), float("nan"))
    for step in range(3):
        assert not _train_step(model, opt, guard, nan, step)
    with pytest.raises(DivergenceError, match=r"toy: non-finite loss at step 3"):
        _train_step(model, opt, guard, nan, 3)
    assert opt.param_groups[0]["lr"] == pytest.approx(0.1 / 8)


def test_optimiser_state_is_restored():
    model, opt, guard = _setup(snapshot_every=1)
    x = torch.randn(8, 4)
    assert _train_step(model, opt, guard, x, 0)
    assert _train_step(model, opt, guard, x, 1)  # snapshots after each step
    saved = opt.state_dict()["state"][0]["exp_avg"].clone()
    assert not guard.check(torch.tensor(float("inf")), 2)
    assert torch.equal(opt.state_dict()["state"][0]["exp_avg"], saved)
    assert guard.check([torch.tensor(1.0), 2.0], 3)
    assert not guard.check([torch.tensor(1.0), float("nan")], 3)
