"""`eggscene render --compare`: each half of the picture is exactly `render` of its side,
for a still and for every frame of an animation."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image, ImageSequence

from eggscene import cli

SCENE = "scenes/two_lights.yaml"
SETS = ["--set", "window.size=[96, 80]"]


def _image(path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"))


@pytest.mark.parametrize("compare", [["output.encoding=srgb"],
                                     ["lighting.shading=flat", "lighting.model=blinn"]])
def test_each_half_is_render_of_its_side_byte_for_byte(gl_context, tmp_path, compare):
    both, left, right = (tmp_path / f"{n}.png" for n in ("both", "left", "right"))
    args = [a for c in compare for a in ("--compare", c)]
    assert cli.main(["render", SCENE, *SETS, *args, "-o", str(both)]) == 0
    assert cli.main(["render", SCENE, *SETS, "-o", str(left)]) == 0
    sets = [a for c in compare for a in ("--set", c)]
    assert cli.main(["render", SCENE, *SETS, *sets, "-o", str(right)]) == 0
    picture = _image(both)
    assert picture.shape == (80, 192, 3)
    assert np.array_equal(picture[:, :96], _image(left))
    assert np.array_equal(picture[:, 96:], _image(right))
    assert not np.array_equal(picture[:, :96], picture[:, 96:])


def test_each_frame_of_a_compared_animation_is_its_sides_frames(gl_context, tmp_path):
    both, left, right = (tmp_path / f"{n}.apng" for n in ("both", "left", "right"))
    common = ["scenes/egg_yellow.yaml", *SETS, "--frames", "3", "--fps", "2"]  # it spins
    assert cli.main(["render", *common, "--compare", "lighting.shading=gouraud",
                     "-o", str(both)]) == 0  # fmt: skip
    assert cli.main(["render", *common, "-o", str(left)]) == 0
    assert cli.main(["render", *common, "--set", "lighting.shading=gouraud",
                     "-o", str(right)]) == 0  # fmt: skip

    def frames(path):
        return [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(Image.open(path))]

    pairs = list(zip(frames(both), frames(left), frames(right), strict=True))
    assert len(pairs) == 3
    for b, lf, rf in pairs:
        assert np.array_equal(b[:, :96], lf) and np.array_equal(b[:, 96:], rf)
    assert not np.array_equal(pairs[0][1], pairs[2][1])  # the frames do move


def test_compare_is_one_scene_file_at_a_time(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        cli.main(["render", SCENE, SCENE, "--compare", "lighting.model=blinn",
                  "-o", str(tmp_path) + "/"])  # fmt: skip
    assert exit_.value.code == 2
    assert "--compare: one scene file at a time" in capsys.readouterr().err
