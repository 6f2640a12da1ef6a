"""The paper's policy augmentations, batched on tensors on the training device.

Random erasing, colour jitter, Gaussian noise and Gaussian blur, each drawn per
image but applied to the whole batch at once: no per-image Python or PIL, so the
augmentations never become the bottleneck of policy training. A random shift of a
few pixels (off in the paper's settings) moves the gripper and its target together,
so it keeps the label of every decision that hinges on where one is from the other.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F


@dataclass(frozen=True)
class AugmentConfig:
    erasing_p: float = 0.5
    erasing_scale: tuple[float, float] = (0.02, 0.1)
    jitter: float = 0.05
    noise_std: float = 0.02
    blur_p: float = 0.3
    blur_sigma: tuple[float, float] = (0.1, 1.0)
    shift: int = 0  # largest translation in pixels (edges replicated); 0: none


def _uniform(n: int, lo: float, hi: float, g: torch.Generator, device: torch.device) -> torch.Tensor:
    return torch.rand(n, generator=g, device=device) * (hi - lo) + lo


def random_erasing(x: torch.Tensor, p: float, scale: tuple[float, float], g: torch.Generator) -> torch.Tensor:
    """Blank a random square (area fraction in `scale`) with noise, in a share `p` of the images."""
    b, _, h, w = x.shape
    dev = x.device
    side = (_uniform(b, *scale, g, dev).sqrt() * h).long().clamp(1, h)
    top = (torch.rand(b, generator=g, device=dev) * (h - side + 1)).long()
    left = (torch.rand(b, generator=g, device=dev) * (w - side + 1)).long()
    rows = torch.arange(h, device=dev)[None, :]
    cols = torch.arange(w, device=dev)[None, :]
    in_r = (rows >= top[:, None]) & (rows < (top + side)[:, None])
    in_c = (cols >= left[:, None]) & (cols < (left + side)[:, None])
    on = torch.rand(b, generator=g, device=dev) < p
    mask = (in_r[:, :, None] & in_c[:, None, :] & on[:, None, None])[:, None]
    fill = torch.rand(x.shape, generator=g, device=dev).mul_(2).sub_(1)
    return torch.where(mask, fill, x)


def colour_jitter(x: torch.Tensor, strength: float, g: torch.Generator) -> torch.Tensor:
    """Brightness, contrast and saturation scaled by factors in [1 - strength, 1 + strength]."""
    b = x.shape[0]
    dev = x.device
    f = lambda: _uniform(b, 1 - strength, 1 + strength, g, dev)[:, None, None, None]  # noqa: E731
    y = x.add(1).div_(2)  # one new tensor, the rest in place: the same operations in the same order
    y.mul_(f())
    mean = y.mean(dim=(1, 2, 3), keepdim=True)
    y.sub_(mean).mul_(f()).add_(mean)
    grey = y.mean(dim=1, keepdim=True)
    y.sub_(grey).mul_(f()).add_(grey)
    return y.clamp_(0, 1).mul_(2).sub_(1)


def gaussian_blur(x: torch.Tensor, p: float, sigma: tuple[float, float], g: torch.Generator) -> torch.Tensor:
    """Separable 5-tap blur with a per-image sigma, in a share `p` of the images (depthwise conv, one call over
    the images drawn for it: each image's channels are their own groups, so leaving the others out changes no bit)."""
    b, c, h, w = x.shape
    dev = x.device
    s = _uniform(b, *sigma, g, dev)
    on = torch.rand(b, generator=g, device=dev) < p
    picked = on.nonzero().squeeze(1)
    n = len(picked)
    if n == 0:
        return x.contiguous()  # the layout the blur has always returned: the next convs' kernels follow it
    taps = torch.arange(-2, 3, device=dev, dtype=x.dtype)
    k = torch.exp(-(taps[None, :] ** 2) / (2 * s[picked, None] ** 2))
    k = k / k.sum(dim=1, keepdim=True)  # (n, 5)
    kc = k.repeat_interleave(c, dim=0)  # (n*C, 5)
    y = x[picked].reshape(1, n * c, h, w)
    y = F.conv2d(F.pad(y, (2, 2, 0, 0), mode="replicate"), kc[:, None, None, :], groups=n * c)
    y = F.conv2d(F.pad(y, (0, 0, 2, 2), mode="replicate"), kc[:, None, :, None], groups=n * c)
    out = x.clone(memory_format=torch.contiguous_format)  # one copy, in the layout the blur has always returned
    return out.index_copy_(0, picked, y.reshape(n, c, h, w))


def random_shift(x: torch.Tensor, pad: int, g: torch.Generator) -> torch.Tensor:
    """Translate each image by up to `pad` pixels on each axis, replicating the edges (one gather for the batch)."""
    b, c, h, w = x.shape
    dev = x.device
    padded = F.pad(x, (pad, pad, pad, pad), mode="replicate")
    dy = torch.randint(0, 2 * pad + 1, (b,), generator=g, device=dev)
    dx = torch.randint(0, 2 * pad + 1, (b,), generator=g, device=dev)
    rows = (dy[:, None] + torch.arange(h, device=dev))[:, :, None]  # (B, H, 1)
    cols = (dx[:, None] + torch.arange(w, device=dev))[:, None, :]  # (B, 1, W)
    out = padded[torch.arange(b, device=dev)[:, None, None], :, rows, cols]  # (B, H, W, C)
    return out.permute(0, 3, 1, 2).contiguous()


def augment(x: torch.Tensor, cfg: AugmentConfig, g: torch.Generator) -> torch.Tensor:
    """x: (B, 3, 64, 64) float in [-1, 1] -> augmented, same shape and range."""
    if cfg.shift > 0:
        x = random_shift(x, cfg.shift, g)
    if cfg.jitter > 0:
        x = colour_jitter(x, cfg.jitter, g)
    if cfg.blur_p > 0:
        x = gaussian_blur(x, cfg.blur_p, cfg.blur_sigma, g)
    if cfg.noise_std > 0:
        x = x.add(torch.randn(x.shape, generator=g, device=x.device).mul_(cfg.noise_std)).clamp_(-1, 1)
    if cfg.erasing_p > 0:
        x = random_erasing(x, cfg.erasing_p, cfg.erasing_scale, g)
    return x
