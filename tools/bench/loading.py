"""Loading hostile scenes: tens of thousands of objects (half without a name, which must be
numbered in about linear time) and thousands of near-miss names (whose suggestions have a
budget of comparisons), each against a tenth of it, so that the ratio shows the growth
(about 10 is linear; 100 would be quadratic); and hostile formulas: the red team's 25 nested
levels checked and built against 12 (about 2 is linear; derivatives as trees would double
with each level), a formula over the operations budget refused at 2048 x 2048 against the
same checked and built at 64 x 64 (at most about 1: refused before any work that grows with
the grid). tests/unit/test_hostile.py and test_expression_dag.py count the work; the time
is measured here."""

from __future__ import annotations

from tools.bench.figures import Result, measure

LIT = "lights: [{position: [0, 0, 10]}]\n"
GOAL_SECONDS = 20.0  # minutes before the numbering and the suggestions were bounded
FORMULA_GOAL_SECONDS = 1.0  # a check in a second; the nested formula's never ended as trees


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


def nested(levels: int) -> str:
    """A formula of `levels` nested products (the red team's kind: 25 levels in 164
    characters), whose derivative as a tree doubles with every level."""
    f = "u"
    for k in range(levels):
        f = f"({f})*v+u" if k % 2 else f"sin({f})*u"
    return f


COSTLY = "+".join(f"sin({k}*u+v)*cos(u*{k})" for k in range(60))  # 1,299 characters


def parametric_text(x: str, resolution: int) -> str:
    """A scene of one parametric surface whose x is the formula `x`."""
    return (f'objects:\n  - shape: parametric\n    x: "{x}"\n    y: v\n    z: u*v\n'
            f"    resolution: {resolution}\nlights: []\n")  # fmt: skip


def bench_loading(quick: bool) -> list[Result]:
    from eggscene.config.loader import load_scene_text
    from eggscene.errors import SceneError
    from eggscene.geometry import bounds, parametric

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

    def build(text: str) -> None:
        parametric.surface.cache_clear()  # each run from cold caches, as a first load is
        bounds.coarse_box.cache_clear()
        try:
            parametric.mesh(load_scene_text(text).objects[0].shape)
        except SceneError:
            pass

    for name, big, small, baseline in (
        ("check and build the 25-level nested formula at 256: vs 12 levels",
         parametric_text(nested(25), 256), parametric_text(nested(12), 256), "12 levels"),
        ("refuse a formula over the budget at 2048: vs checking and building it at 64",
         parametric_text(COSTLY, 2048), parametric_text(COSTLY, 64), "checked and built at 64"),
    ):  # fmt: skip
        timing = measure(lambda big=big: build(big), runs, 1)
        results.append(Result(
            "loading", name, timing, baseline, measure(lambda small=small: build(small), runs, 1),
            goal=f"< {FORMULA_GOAL_SECONDS:g} s", met=timing.median < FORMULA_GOAL_SECONDS,
        ))  # fmt: skip
    return results
