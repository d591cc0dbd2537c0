"""Loading hostile scenes: tens of thousands of objects (half without a name, which must be
numbered in about linear time) and thousands of near-miss names (whose suggestions have a
budget of comparisons), each against a tenth of it, so that the ratio shows the growth
(about 10 is linear; 100 would be quadratic). tests/unit/test_hostile.py counts the work;
the time is measured here."""

from __future__ import annotations

from tools.bench.figures import Result, measure

LIT = "lights: [{position: [0, 0, 10]}]\n"
GOAL_SECONDS = 20.0  # minutes before the numbering and the suggestions were bounded


def objects_text(count: int) -> str:
    """`count` eggs, half of them unnamed, half named egg0, egg1, ...: a scene that loads."""
    half = count // 2
    unnamed = "".join("  - {shape: egg, resolution: 4}\n" for _ in range(half))
    named = "".join(f"  - {{name: egg{i}, shape: egg, resolution: 4}}\n" for i in range(half))
    return LIT + "objects:\n" + unnamed + named


def near_miss_text(count: int) -> str:
    """`count` materials and `count` objects, each naming a material that is not there (one
    letter more): `count` errors, each worth a suggestion."""
    materials = "".join(f"  mat_{i:05d}: {{}}\n" for i in range(count))
    objects = "".join(f"  - {{shape: egg, material: mat_{i:05d}x}}\n" for i in range(count))
    return LIT + "materials:\n" + materials + "objects:\n" + objects


def bench_loading(quick: bool) -> list[Result]:
    from eggscene.config.loader import load_scene_text
    from eggscene.errors import SceneError

    runs = 1 if quick else 3

    def load(text: str) -> None:
        try:
            load_scene_text(text)
        except SceneError:
            pass

    results = []
    for name, make, count in (("objects, half unnamed", objects_text, 20_000),
                              ("near-miss material names", near_miss_text, 3_000)):  # fmt: skip
        big, small = make(count), make(count // 10)
        timing = measure(lambda big=big: load(big), runs, 0)
        results.append(Result(
            "loading", f"check {count:,} {name}: vs {count // 10:,}", timing,
            f"{count // 10:,} of them", measure(lambda small=small: load(small), runs, 1),
            goal=f"< {GOAL_SECONDS:g} s", met=timing.median < GOAL_SECONDS,
        ))  # fmt: skip
    return results
