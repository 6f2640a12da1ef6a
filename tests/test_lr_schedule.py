"""The policy's learning-rate schedule (`train.lr_schedule`): the factors, and the trainer following them."""
import math

import pytest
import torch

from crilx.bench.run import _fake
from crilx.models.policy import CNNPolicy
from crilx.train.augment import AugmentConfig
from crilx.train.lr_schedule import LR_SCHEDULES, cosine, schedule
from crilx.train.policy_trainer import PolicyTrainer

CPU = torch.device("cpu")


def test_cosine_falls_from_the_base_rate_to_zero_over_a_fit_and_constant_stays():
    assert cosine(0, 10) == 1.0
    assert cosine(5, 10) == pytest.approx(0.5)
    assert 0 < cosine(9, 10) < 0.03
    assert all(cosine(i + 1, 10) < cosine(i, 10) for i in range(9))
    assert {LR_SCHEDULES["constant"](i, 10) for i in range(10)} == {1.0}
    with pytest.raises(ValueError, match="lr schedule 'step' is unknown; allowed: constant, cosine"):
        schedule("step")


def _trainer(**settings) -> PolicyTrainer:
    torch.manual_seed(0)
    return PolicyTrainer(CNNPolicy(), 1e-3, AugmentConfig(), CPU, seed=0, **settings)


def test_each_fit_runs_the_cosine_from_the_base_rate_and_ends_back_on_it():
    trainer = _trainer(lr_schedule="cosine")
    seen: list[float] = []
    for _ in range(2):  # a second stage starts the schedule again
        seen.clear()
        trainer.fit(_fake(100), 6, 8, on_step=lambda *_: seen.append(trainer.optimizer.param_groups[0]["lr"]))
        assert seen == pytest.approx([1e-3 * cosine(i, 6) for i in range(6)])
        assert trainer.optimizer.param_groups[0]["lr"] == 1e-3


def test_the_constant_schedule_trains_exactly_as_the_trainer_without_one():
    """Against a trainer whose rate is never touched (the schedule's setter a no-op): the same loss and weights,
    bit for bit, so the constant schedule's per-update rate (start x 1 x rollbacks) is exactly the rate it was."""
    plain, constant = _trainer(), _trainer(lr_schedule="constant")
    plain._set_lr = lambda run, factor: None  # the trainer as it was before schedules existed
    a, b = plain.fit(_fake(100), 4, 8), constant.fit(_fake(100), 4, 8)
    assert a["final_loss"] == b["final_loss"]
    assert all(torch.equal(p, q) for p, q in zip(plain.policy.parameters(), constant.policy.parameters()))
    cosine_trained = _trainer(lr_schedule="cosine")
    cosine_trained.fit(_fake(100), 4, 8)
    assert not all(torch.equal(p, q) for p, q in zip(plain.policy.parameters(), cosine_trained.policy.parameters()))


def test_a_rollback_halves_the_scheduled_rate_for_the_rest_of_the_fit_and_after_it():
    trainer = _trainer(lr_schedule="cosine")
    seen: list[float] = []

    def on_step(step: int, _loss: float) -> None:
        seen.append(trainer.optimizer.param_groups[0]["lr"])
        if step == 1:
            trainer.guard.snapshot()
            trainer.guard._recover(step, "a test's rollback")

    trainer.fit(_fake(100), 5, 8, on_step=on_step)
    want = [1e-3 * cosine(i, 5) * (0.5 if i > 1 else 1.0) for i in range(5)]
    assert seen == pytest.approx(want)
    assert trainer.optimizer.param_groups[0]["lr"] == pytest.approx(5e-4)
    assert math.isfinite(trainer.fit(_fake(100), 2, 8)["final_loss"])
