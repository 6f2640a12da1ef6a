"""Differentiable augmentation: each transform changes images, keeps their range and lets gradients through."""

import pytest
import torch

from crilx.models.diffaugment import TRANSFORMS, check_policy, cutout, diff_augment, translation


def _g(seed: int = 0) -> torch.Generator:
    g = torch.Generator()
    g.manual_seed(seed)
    return g


@pytest.mark.parametrize("name", TRANSFORMS)
def test_each_transform_is_differentiable_and_random(name):
    x = (torch.rand(8, 3, 64, 64) * 2 - 1).requires_grad_(True)
    y = diff_augment(x, (name,), _g())
    assert y.shape == x.shape and not torch.equal(y, x)
    y.sum().backward()
    assert x.grad is not None and x.grad.abs().sum() > 0
    assert torch.equal(diff_augment(x, (name,), _g(1)), diff_augment(x, (name,), _g(1)))


def test_translation_moves_content_and_fills_with_zero():
    x = torch.zeros(64, 1, 64, 64)
    x[:, :, 32, 32] = 1.0  # one lit pixel
    y = translation(x, _g())
    assert torch.allclose(y.sum((1, 2, 3)), torch.ones(64))  # shifts by at most 8: the pixel is never lost
    moved = (y[:, 0, 32, 32] == 0).float().mean()
    assert moved > 0.8
    rows = y[:, 0].sum(2).argmax(1)
    assert (rows - 32).abs().max() <= 8
    edge = translation(torch.ones(64, 1, 64, 64), _g())
    assert (edge == 0).any() and set(edge.unique().tolist()) <= {0.0, 1.0}


def test_cutout_blanks_a_quarter_at_most():
    y = cutout(torch.ones(16, 3, 64, 64), _g())
    blank = (y == 0).float().mean((1, 2, 3))
    assert (blank > 0).all() and (blank <= 0.25 + 1e-6).all()


def test_policy_is_checked_and_put_in_order():
    assert check_policy(["cutout", "color"]) == ("color", "cutout")
    assert check_policy([]) == ()
    with pytest.raises(ValueError, match="unknown GAN augmentation"):
        check_policy(["rotate"])
