"""Differentiable augmentation for GANs trained on a few images (Zhao et al., 2020, "DiffAugment").

Why: a critic that sees the same 20 first frames of a task again and again memorises them within a
few hundred steps, and its gradients stop telling the generator anything. Augmenting *both* the real
and the generated images with the same random, differentiable transforms before the critic sees them
keeps the critic from memorising, while the generator still learns the unaugmented distribution (the
transforms are applied to its output, not learned by it). Every transform is drawn per image from the
model's own torch RNG, so a run replays exactly on resume.

Images are (B, C, H, W) in [-1, 1]. Transforms, in the order applied:
  color        brightness +-0.5, saturation x[0, 2], contrast x[0.5, 1.5] (on the [0, 1] scale)
  translation  shift by up to 1/8 of the side, zero (black) where the image moved away
  cutout       a square of half the side blanked to 0 at a random place
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
import torch.nn.functional as F

TRANSFORMS = ("color", "translation", "cutout")


def check_policy(policy: Sequence[str]) -> tuple[str, ...]:
    """The transforms named in `policy`, in canonical order; a one-line error for an unknown name."""
    unknown = sorted(set(policy) - set(TRANSFORMS))
    if unknown:
        raise ValueError(f"unknown GAN augmentation {', '.join(unknown)}; known: {', '.join(TRANSFORMS)}")
    return tuple(t for t in TRANSFORMS if t in policy)


def _rand(b: int, g: torch.Generator, device: torch.device) -> torch.Tensor:
    return torch.rand(b, 1, 1, 1, generator=g, device=device)


def color(x: torch.Tensor, g: torch.Generator) -> torch.Tensor:
    y = (x + 1) / 2
    dev = x.device
    y = y + (_rand(len(y), g, dev) - 0.5)
    mean = y.mean(1, keepdim=True)
    y = (y - mean) * (_rand(len(y), g, dev) * 2) + mean
    mean = y.mean((1, 2, 3), keepdim=True)
    y = (y - mean) * (_rand(len(y), g, dev) + 0.5) + mean
    return y * 2 - 1


def translation(x: torch.Tensor, g: torch.Generator, ratio: float = 0.125) -> torch.Tensor:
    """Shift each image by an integer offset in [-ratio * side, ratio * side] per axis; vacated pixels are 0."""
    b, _, h, w = x.shape
    sh, sw = int(h * ratio + 0.5), int(w * ratio + 0.5)
    dev = x.device
    dy = torch.randint(-sh, sh + 1, (b, 1, 1), generator=g, device=dev)
    dx = torch.randint(-sw, sw + 1, (b, 1, 1), generator=g, device=dev)
    rows = torch.arange(h, device=dev)[None, :, None] + dy  # (B, H, 1): source row of each target row
    cols = torch.arange(w, device=dev)[None, None, :] + dx  # (B, 1, W)
    rows = rows.clamp(-1, h) + 1  # into the zero-padded image: 0 and h+1 are the padding
    cols = cols.clamp(-1, w) + 1
    padded = F.pad(x, (1, 1, 1, 1))
    flat = padded.flatten(2)  # (B, C, (H+2)(W+2))
    index = (rows * (w + 2) + cols).flatten(1)  # (B, H*W)
    out = flat.gather(2, index[:, None, :].expand(-1, x.shape[1], -1))
    return out.view_as(x)


def cutout(x: torch.Tensor, g: torch.Generator, ratio: float = 0.5) -> torch.Tensor:
    b, _, h, w = x.shape
    ch, cw = int(h * ratio + 0.5), int(w * ratio + 0.5)
    dev = x.device
    top = torch.randint(0, h + (1 - ch % 2), (b, 1, 1), generator=g, device=dev) - ch // 2
    left = torch.randint(0, w + (1 - cw % 2), (b, 1, 1), generator=g, device=dev) - cw // 2
    rows = torch.arange(h, device=dev)[None, :, None]
    cols = torch.arange(w, device=dev)[None, None, :]
    inside = (rows >= top) & (rows < top + ch) & (cols >= left) & (cols < left + cw)
    return x * (~inside)[:, None].to(x.dtype)


_APPLY = {"color": color, "translation": translation, "cutout": cutout}


def diff_augment(x: torch.Tensor, policy: Sequence[str], g: torch.Generator) -> torch.Tensor:
    """`x` through each transform of `policy` (already checked, canonical order); the identity for ()."""
    for name in policy:
        x = _APPLY[name](x, g)
    return x
