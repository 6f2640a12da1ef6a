"""A contact sheet of demonstrations, to check by eye what the store holds before training on it."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from crilx.io import atomic_write_bytes
from crilx.sim.actions import NAMES
from crilx.trajectories import Trajectories

SCALE = 3  # 64x64 frames are too small to judge at their own size
GAP = 8
LABEL_H = 16
HEADER_H = 18


def strip_indices(length: int, strip: int) -> np.ndarray:
    """`strip` frame indices spread evenly from the second frame to the last (the first is shown apart)."""
    if length <= 1:
        return np.zeros(0, np.int64)
    return np.unique(np.linspace(1, length - 1, min(strip, length - 1)).round().astype(np.int64))


def show(trajs: Trajectories, out: Path, episodes: int = 4, strip: int = 8) -> Path:
    """Write a PNG grid: a row per episode, its first frame, then `strip` frames evenly over time.

    Each frame is labelled with its index and the action taken there.
    """
    from PIL import Image, ImageDraw

    if trajs.num_episodes == 0:
        raise ValueError("no episodes to show")
    n = min(episodes, trajs.num_episodes)
    cell = 64 * SCALE
    row_h = HEADER_H + cell + LABEL_H
    width = GAP + (cell + GAP) * (1 + strip) + GAP
    sheet = Image.new("RGB", (width, GAP + n * (row_h + GAP)), "white")
    draw = ImageDraw.Draw(sheet)
    for row in range(n):
        frames, actions = trajs.episode(row)
        y = GAP + row * (row_h + GAP)
        draw.text((GAP, y + 2), f"episode {row}: {len(frames)} frames, task {int(trajs.task[row])}", fill="black")
        picks = [0, *strip_indices(len(frames), strip).tolist()]
        for col, t in enumerate(picks):
            x = GAP + col * (cell + GAP) + (GAP if col else 0)  # the first frame stands apart from the strip
            img = Image.fromarray(np.asarray(frames[t])).resize((cell, cell), Image.NEAREST)
            sheet.paste(img, (x, y + HEADER_H))
            draw.text((x + 2, y + HEADER_H + cell + 2), f"t={t} {NAMES[int(actions[t])]}", fill="black")
    buf = io.BytesIO()
    sheet.save(buf, format="PNG")
    return atomic_write_bytes(out, buf.getvalue())
