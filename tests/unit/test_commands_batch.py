"""How many processes a batch gets by default (eggscene.commands.batch.auto_workers): one
for a small batch, more only as its pixels repay starting them."""

from __future__ import annotations

from eggscene.commands.batch import WORKER_WORK, Job, auto_workers


def jobs(count: int, size: tuple[int, int] | None, frames: int | None = None) -> list[Job]:
    return [Job(f"s{i}.yaml", f"out/s{i}.png", (), size, 0.0, frames, 24.0)
            for i in range(count)]  # fmt: skip


def test_a_small_batch_is_drawn_in_this_process():
    assert auto_workers(jobs(16, (200, 200)), cpus=2) == 1  # the 16 small scenes
    assert auto_workers(jobs(1, (4000, 4000), frames=100), cpus=8) == 1  # one job


def test_a_large_batch_gets_a_worker_per_core_at_most():
    side = int((WORKER_WORK / 4) ** 0.5) + 1
    assert auto_workers(jobs(40, (side, side)), cpus=2) == 2  # ten workers' worth, 2 cores
    assert auto_workers(jobs(4, (side * 3, side * 3)), cpus=16) == 4  # one per job at most
    # 8 jobs of a quarter each: two workers' worth
    assert auto_workers(jobs(8, (side, side)), cpus=16) == 2


def test_animations_count_every_frame_and_no_size_the_default_window():
    assert auto_workers(jobs(4, (400, 400), frames=240), cpus=2) == 2
    assert auto_workers(jobs(4, None), cpus=2) == 1  # 4 stills of 800 x 800
