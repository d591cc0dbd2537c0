"""A figure of the benchmark: its timing (median and quartiles of repeated runs, after a
warm-up) and its row (against a baseline measured in the same run, a goal); the scenes
every section draws."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"


@dataclass
class Timing:
    """Seconds per run: median and quartiles over `runs` runs after the warm-up."""

    median: float
    p25: float
    p75: float
    runs: int

    @property
    def spread(self) -> str:
        return f"±{(self.p75 - self.p25) / 2 / self.median:.0%}" if self.median else ""


@dataclass
class Result:
    section: str
    name: str
    timing: Timing
    baseline: str | None = None
    baseline_timing: Timing | None = None
    goal: str | None = None
    met: bool | None = None
    extra: dict = field(default_factory=dict)

    @property
    def ratio(self) -> float | None:
        """How many times the baseline's time this takes (< 1: faster than the baseline)."""
        if self.baseline_timing is None or not self.baseline_timing.median:
            return None
        return self.timing.median / self.baseline_timing.median


def sample_runs(fn: Callable[[], object], runs: int, warmup: int = 3) -> list[float]:
    """Seconds of each of `runs` calls of `fn`, after `warmup` untimed ones."""
    for _ in range(warmup):
        fn()
    samples = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return samples


def timing_of(samples: list[float]) -> Timing:
    q = statistics.quantiles(samples, n=4) if len(samples) > 1 else samples * 3
    return Timing(statistics.median(samples), q[0], q[2], len(samples))


def measure(fn: Callable[[], object], runs: int, warmup: int = 2) -> Timing:
    return timing_of(sample_runs(fn, runs, warmup))
