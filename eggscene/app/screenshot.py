"""The `S` (the picture alone) and `Shift+S` (what the window shows) screenshots: where one
is saved, and saving the framebuffer's pixels there."""

from __future__ import annotations

from datetime import datetime
from pathlib import Path
from typing import TextIO

import numpy as np
from PIL import Image


def screenshot_path(scene_path: Path, now: datetime | None = None) -> Path:
    """`<scene stem>-<date>-<time>.png` beside the scene, never overwriting an earlier one."""
    stamp = (now or datetime.now()).strftime("%Y%m%d-%H%M%S")
    path = scene_path.with_name(f"{scene_path.stem}-{stamp}.png")
    n = 1
    while path.exists():
        path = scene_path.with_name(f"{scene_path.stem}-{stamp}-{n}.png")
        n += 1
    return path


def save_screenshot(pixels: np.ndarray, scene_path: Path, err: TextIO) -> Path | None:
    """`pixels` (H, W, 3, top row first) saved beside the scene; the path, or None (said on
    `err`) when it could not be written: a full disk must not end the app."""
    path = screenshot_path(scene_path)
    try:
        Image.fromarray(pixels).save(path)
    except OSError as error:
        print(f"screenshot not saved: {error}", file=err, flush=True)
        return None
    return path
