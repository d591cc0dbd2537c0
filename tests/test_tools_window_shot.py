"""`python -m tools.window_shot`: the real window under Xvfb, grabbed into a PNG."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tools import window_shot

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb is not installed (apt install xvfb)")
def test_the_shot_is_the_window_with_its_hud(tmp_path: Path, capsys: pytest.CaptureFixture):
    out = tmp_path / "shot.png"
    status = window_shot.main(
        [str(ROOT / "scenes" / "two_lights.yaml"), "-o", str(out), "--size", "320x240"]
    )
    assert status == 0
    assert capsys.readouterr().out.strip() == f"{out}: 320 x 240"
    image = np.asarray(Image.open(out).convert("RGB")).astype(int)
    assert image.shape == (240, 320, 3)
    top = image[:40, :160]  # the HUD's title line: grey-white text
    assert ((top.min(axis=2) > 150) & (np.ptp(top, axis=2) < 40)).sum() > 50
    middle = image[80:200, 110:210]  # the egg, lit blue on its right
    assert middle[..., 2].max() > 150


def test_a_bad_size_is_a_usage_error(capsys: pytest.CaptureFixture):
    with pytest.raises(SystemExit) as exit_:
        window_shot.main(["scenes/two_lights.yaml", "-o", "x.png", "--size", "big"])
    assert exit_.value.code == 2
    assert "--size must be WxH" in capsys.readouterr().err
