"""`eggscene render A.yaml B.yaml ... -o DIR/`: each scene into DIR/<stem>.png (.gif with
--frames) in --jobs spawned processes; a broken scene is reported with its place and does
not stop the others (exit status 1); each output is its single render."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from eggscene import cli

SCENES = Path(__file__).parents[2] / "scenes"


def _single(tmp_path: Path, name: str, *args: str) -> np.ndarray:
    out = tmp_path / "single" / f"{name}.png"
    out.parent.mkdir(exist_ok=True)
    assert cli.main(["render", str(SCENES / f"{name}.yaml"), "-o", str(out), *args]) == 0
    return np.asarray(Image.open(out))


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_each_output_is_its_single_render_and_a_broken_scene_stops_none(tmp_path, capsys,
                                                                         jobs):  # fmt: skip
    broken = tmp_path / "broken.yaml"
    broken.write_text("camera:\n  fov_y: 400\n")
    scenes = [str(SCENES / "egg_yellow.yaml"), str(broken), str(SCENES / "two_lights.yaml")]
    out = tmp_path / "out"
    status = cli.main(["render", *scenes, "-o", f"{out}/", "--size", "48x40", "--jobs", jobs,
                       "--time", "1"])  # fmt: skip
    assert status == 1
    captured = capsys.readouterr()
    assert sorted(p.name for p in out.iterdir()) == ["egg_yellow.png", "two_lights.png"]
    for name in ("egg_yellow", "two_lights"):
        want = _single(tmp_path, name, "--size", "48x40", "--time", "1")
        assert np.array_equal(np.asarray(Image.open(out / f"{name}.png")), want)
        assert f"{out / name}.png: 48x40" in captured.out
    assert f"{broken}:2:10: camera.fov_y: 400 is out of range" in captured.err
    assert f"{broken}:1:1: no 'objects'" in captured.err  # every problem, each placed
    assert "1 of 3 scenes failed" in captured.err


def test_with_frames_each_scene_is_a_gif(tmp_path, capsys):
    out = tmp_path / "out"
    scenes = [str(SCENES / "egg_yellow.yaml"), str(SCENES / "torus.yaml")]
    assert cli.main(["render", *scenes, "-o", str(out) + "/", "--size", "24x24", "--frames",
                     "3", "--jobs", "2"]) == 0  # fmt: skip
    assert sorted(p.name for p in out.iterdir()) == ["egg_yellow.gif", "torus.gif"]
    assert Image.open(out / "egg_yellow.gif").n_frames == 3


def test_two_scenes_with_one_stem_are_a_usage_error(tmp_path, capsys):
    (tmp_path / "a").mkdir()
    shutil.copy(SCENES / "torus.yaml", tmp_path / "a" / "torus.yaml")
    with pytest.raises(SystemExit) as exit_:
        cli.main(["render", str(SCENES / "torus.yaml"), str(tmp_path / "a" / "torus.yaml"),
                  "-o", str(tmp_path / "out")])  # fmt: skip
    assert exit_.value.code == 2 and "two scenes would write" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("when", ["early", "writing"])
def test_ctrl_c_stops_a_batch_at_once_writing_nothing_more(tmp_path, when):
    import os
    import signal
    import subprocess
    import sys
    import time

    scenes = []
    for k in range(8):  # each a GIF of 40 frames: seconds of work in all
        path = tmp_path / f"s{k}.yaml"
        shutil.copy(SCENES / "teapot.yaml", path)
        scenes.append(str(path))
    out = tmp_path / "out"
    process = subprocess.Popen(
        [sys.executable, "-m", "eggscene", "render", *scenes, "-o", f"{out}/", "--jobs", "2",
         "--frames", "60", "--size", "256x256"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True,
    )  # fmt: skip
    deadline = time.monotonic() + 60
    if when == "early":  # while the workers start (import pyglet, make a context)
        while not out.exists() and time.monotonic() < deadline:
            time.sleep(0.01)
        time.sleep(0.3)
    while when == "writing" and not (out.exists() and any(out.iterdir())) \
            and time.monotonic() < deadline:  # fmt: skip
        time.sleep(0.05)  # the workers have started writing
    assert process.poll() is None, "the batch ended before Ctrl+C could be tested"
    os.killpg(process.pid, signal.SIGINT)  # as the terminal does: the whole group
    _, err = process.communicate(timeout=60)
    written = sorted(p.name for p in out.iterdir())
    time.sleep(1.0)
    assert sorted(p.name for p in out.iterdir()) == written, "outputs were written after exit"
    assert process.returncode == 130
    # at once, not after the batch (no time asserted: the machine's load would decide it):
    # nothing written after the exit, and not every output written
    assert b"Traceback" not in err, err.decode()
    assert all(not name.endswith(".tmp") for name in written), written
    assert len([n for n in written if n.endswith(".gif")]) < len(scenes)


def _ended(pids: list[int], wait: float = 20) -> bool:
    """Whether the processes `pids` are gone (reaped: by the pool or by `_stop`, so not
    through our own wait, which would race theirs), waiting up to `wait` seconds."""
    import os
    import time

    deadline = time.monotonic() + wait
    while time.monotonic() < deadline:
        alive = []
        for pid in pids:
            try:
                os.kill(pid, 0)
                alive.append(pid)
            except ProcessLookupError:
                pass
        if not alive:
            return True
        time.sleep(0.05)
    return False


def test_ctrl_c_while_the_pool_spawns_its_workers_stops_before_any_job(tmp_path, monkeypatch,
                                                                       capsys):  # fmt: skip
    """The Ctrl+C arrives (sent to this process) as each worker is spawned, the moment SIGINT
    used to be ignored so that the workers were born ignoring it: the signal was lost and the
    batch drew every scene. Now it is held, and raised once the jobs are submitted: nothing is
    written, nothing printed, the workers are ended."""
    import multiprocessing.context
    import os
    import signal
    import time

    from eggscene.commands import batch

    spawn = multiprocessing.context.SpawnProcess._Popen
    spawned = []

    def interrupted(process_obj: object) -> object:
        os.kill(os.getpid(), signal.SIGINT)  # as the terminal's Ctrl+C reaches the parent
        started = spawn(process_obj)
        spawned.append(started)
        return started

    monkeypatch.setattr(multiprocessing.context.SpawnProcess, "_Popen", staticmethod(interrupted))
    out = tmp_path / "out"
    out.mkdir()
    jobs = [batch.Job(str(SCENES / "teapot.yaml"), str(out / f"s{k}.png"), (), (64, 64), 0.0,
                      None, 30.0) for k in range(4)]  # fmt: skip
    with pytest.raises(KeyboardInterrupt):
        batch.run_batch(jobs, 2)
    assert len(spawned) == 2, "the workers were spawned"
    assert _ended([popen.pid for popen in spawned]), "a worker was left running"
    time.sleep(0.5)
    assert list(out.iterdir()) == []
    captured = capsys.readouterr()
    assert captured.out == "" and "Traceback" not in captured.err, captured
