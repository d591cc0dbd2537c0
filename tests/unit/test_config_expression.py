"""The formula language: what it accepts, its exact derivatives, and hostile input refused
cheaply (counted in lines run and bytes allocated, not timed), located and never run."""

from __future__ import annotations

import numpy as np
import pytest
from counted_work import lines_and_peak

from eggscene import load_scene_text
from eggscene.config import expression as ex
from eggscene.errors import SceneError

U, V = np.float64(0.3), np.float64(0.7)


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        ("(3 + cos(2*pi*v)) * cos(2*pi*u)",
         (3 + np.cos(2 * np.pi * 0.7)) * np.cos(2 * np.pi * 0.3)),
        ("-u**2", -0.09),
        ("2*u/v/3", 2 * 0.3 / 0.7 / 3),
        ("atan2(v, u) + pow(u, v) + min(u, v) - max(u, v) + abs(u - v)",
         np.arctan2(0.7, 0.3) + 0.3**0.7 + 0.3 - 0.7 + 0.4),
        ("e**u * log(v) + sqrt(u) + sinh(u) + cosh(v) + tanh(u) + asin(u) + acos(v) + atan(u)",
         np.e**0.3 * np.log(0.7) + np.sqrt(0.3) + np.sinh(0.3) + np.cosh(0.7) + np.tanh(0.3)
         + np.arcsin(0.3) + np.arccos(0.7) + np.arctan(0.3)),
        ("u" + "+u" * 999, 1000 * 0.3),  # 1000 terms: one level of nesting, not 1000
        ("u +\n  v", 1.0),  # a YAML block's line breaks
    ],
)
def test_formulas_evaluate_as_numpy_would(source, expected):
    assert float(ex.evaluate(ex.parse(source), U, V)) == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize(
    "source",
    [
        "(3 + cos(2*pi*v)) * cos(2*pi*u)",
        "u**3*sqrt(v)/v + atan2(v, u) + pow(u, v) - exp(-u*v)/(1 + v**2)",
        "log(1 + u*v) * tan(v) - asin(u*v) + acos(u/2) + atan(u - v) * tanh(u)",
        "min(u*v, v - u) + max(sin(u), cos(v)) + abs(u - v) + sinh(u)*cosh(v)",
    ],
)
@pytest.mark.parametrize("var", ["u", "v"])
def test_derivatives_agree_with_the_complex_step(source, var):
    node = ex.parse(source)
    h = 1e-30
    du, dv = (1j * h, 0) if var == "u" else (0, 1j * h)
    step = ex.evaluate(node, U + du, V + dv).imag / h
    assert float(ex.evaluate(ex.derivative(node, var), U, V)) == pytest.approx(step, rel=1e-13)


HOSTILE = [
    ("__import__('os')", 0, "unknown function '__import__'"),
    ("__import__('os').system('true')", 16, "the attribute .system cannot be called"),
    ("u.__class__.__bases__", 11, "the attribute .__bases__ is not allowed"),
    ("open('/etc/passwd')", 0, "unknown function 'open'"),
    ("9**9**9", 0, "overflows"),
    ("10**400", 0, "overflows"),
    ("1e400", 0, "number too large"),
    ("9" * 1999, 0, "number too large"),
    ("'a'*10**9", 0, "str 'a' is not allowed"),
    ("u + 'x'", 4, "is not allowed"),
    ("lambda: u", 0, "a lambda is not allowed"),
    ("[u for u in (1, 2)]", 0, "a comprehension is not allowed"),
    ("(u for u in v)", 0, "a comprehension is not allowed"),
    ("u[0]", 0, "a subscript is not allowed"),
    ("sin(u)(v)", 6, "a * is missing between sin(u) and (v)"),
    ("(" * 65 + "u" + ")" * 65, 64, "nests deeper than 64 levels"),
    ("-" * 500 + "u", 64, "nests deeper than 64 levels"),
    ("u" * 2001, 2000, "over the 2,000-character limit"),
    ("sn(u)", 0, "unknown function 'sn'"),
    ("sin", 0, "sin is a function"),
    ("x + 1", 0, "unknown name 'x'"),
    ("u if v else 1", 0, "if/else is not allowed"),
    ("(u := 1)", 1, "an assignment (:=) is not allowed"),
    ("u // v", 2, "the operator // is not allowed"),
    ("u)+(v", 1, "unmatched ')'"),
    ("sin(u, v)", 0, "sin takes 1 argument, got 2"),
    ("u + * v", 4, "syntax error"),
    ("", 0, "empty expression"),
]


@pytest.mark.parametrize(("source", "offset", "message"), HOSTILE)
def test_hostile_formulas_are_refused_at_their_character(source, offset, message, monkeypatch):
    def trap(*args, **kwargs):  # nothing in a formula may reach eval or exec
        raise AssertionError("ran code")

    monkeypatch.setattr("builtins.eval", trap)
    monkeypatch.setattr("builtins.exec", trap)
    raised = []

    def parse() -> None:
        with pytest.raises(ex.ExpressionError) as error:
            ex.parse(source)
        raised.append(error)

    lines, peak = lines_and_peak(parse, memory=True)
    # measured at most 6,941 lines and 270 kB (500 minus signs); computing 9**9**9 would take
    # about 150 MB, 'a'*10**9 a GB, and a walk that grew with its input far more lines
    assert lines < 20_000 and peak < 2_000_000, (lines, peak)
    (caught,) = raised
    assert message in caught.value.message
    assert caught.value.offset == offset


def test_the_tree_is_shallow_for_long_sums_so_no_walk_recurses_deeply():
    node = ex.parse(" * ".join(["(u + v)"] * 200))
    d = ex.derivative(ex.derivative(node, "u"), "v")
    assert np.isfinite(ex.evaluate(d, U, V))


def test_interval_bounds_prove_the_seed_formulas_finite_and_doubt_the_others():
    box = ((0.0, 1.0), (0.0, 1.0))
    assert ex.bounded(ex.parse("(-90*u**5 + 225*u**4 - 270*u**3) * cos(pi*v)"), *box)
    assert ex.bounded(ex.parse("sqrt(1 + u*u) * exp(v) / (2 + sin(u))"), *box)
    assert not ex.bounded(ex.parse("log(v)"), *box)
    assert not ex.bounded(ex.parse("1 / (u - 0.5)"), *box)


def scene(x: str, extra: str = "") -> str:
    return (
        "objects:\n"
        "  - name: s\n"
        "    shape: parametric\n"
        f"    x: {x}\n"
        '    y: "u"\n'
        '    z: "v"\n'
        f"{extra}"
        "lights: [{position: [1, 1, 1]}]\n"
    )


def problems(text: str) -> list[str]:
    with pytest.raises(SceneError) as caught:
        load_scene_text(text, "s.yaml")
    return [str(p) for p in caught.value.problems]


def test_a_problem_is_placed_at_its_character_in_the_file():
    assert problems(scene('"(3 + cos(2*pi*v)) * sn(2*pi*u)"'))[0].startswith(
        "s.yaml:4:29: objects[0].x: unknown function 'sn' (did you mean 'sin'?)")
    assert problems(scene("u + sn(v)"))[0].startswith("s.yaml:4:12: objects[0].x: unknown")
    assert problems(scene("|\n      u +\n        sn(v)"))[0].startswith("s.yaml:6:9: ")


def test_a_formula_not_finite_on_the_grid_names_the_part_and_the_point():
    (message,) = problems(scene('"u + log(v)"', "    u: [0, 2]\n    resolution: 4\n"))
    assert "objects[0].x: log(v) is -inf at (u, v) = (0, 0)" in message


def test_given_normals_need_their_formulas():
    (message,) = problems(scene('"u"', "    normals: given\n"))
    assert "normals: given needs a normal" in message


def test_values_beyond_float32_are_located_errors():
    (message,) = problems(scene('"u + u*1e35"'))
    assert message.startswith("s.yaml:4:13: objects[0].x: u*1e35 is ")  # at the part
    assert "beyond +-1e+30" in message


def test_a_product_is_evaluated_in_the_order_its_bound_was_proven():
    # proven finite as written, left to right; multiplying first would reach inf
    node = ex.parse("1e300*u/1e300*1e10")
    assert ex.bounded(node, (0.0, 1.0), (0.0, 1.0), limit=1e30)
    assert np.isfinite(ex.evaluate(node, np.linspace(0, 1, 11), 0.0)).all()


def test_ranges_near_the_float_limits_are_refused():
    (a, b) = problems(scene('"u"', "    u: [-1e308, 1e308]\n"))
    assert "objects[0].u[0]: -1e+308 is out of range" in a and "objects[0].u[1]" in b


@pytest.mark.parametrize("missing", ["u", "v"])
def test_a_surface_without_area_is_refused_at_check(missing):
    other = "v" if missing == "u" else "u"
    text = (f'objects:\n  - shape: parametric\n    x: "cos({other})"\n    y: "sin({other})"\n'
            f'    z: "{other}"\nlights: []\n')
    (message,) = problems(text)
    assert f"the surface has no area: none of x, y, z depends on {missing}" in message


def test_a_surface_that_collapses_numerically_is_one_line_not_a_traceback(tmp_path, capsys):
    from eggscene.cli import main

    path = tmp_path / "flat.yaml"
    path.write_text('objects:\n  - shape: parametric\n    x: u\n    y: "v - v"\n    z: u\n'
                    "lights: []\n")  # fmt: skip
    assert main(["export", str(path), "-o", str(tmp_path / "out.obj")]) == 1
    err = capsys.readouterr().err
    assert err.strip().splitlines()[-1].startswith("eggscene export: the surface has no area")
    assert "Traceback" not in err and not (tmp_path / "out.obj").exists()


def test_a_derivative_whose_constants_overflow_is_a_located_error_not_a_traceback(
    monkeypatch: pytest.MonkeyPatch,
):
    """A derivative's constant that folds to inf is reported at the part it comes from. The
    fuzzer's case, d/du atan2(u, c) = c / (u^2 + c^2) with c = 1e300, no longer overflows
    (the derivative is scaled: tests/unit/test_expression_derivative_extremes.py), so the
    folding is made to fail here to keep the report's path tested."""
    import importlib

    from eggscene.expression.tree import ExpressionError

    module = importlib.import_module("eggscene.expression.derivative")  # not the function

    text = 'objects: [{shape: parametric, x: u, y: "atan2(u, 1e300)", z: v}]\n'
    load_scene_text(text, "s.yaml")  # loads now

    def overflowing(*args: object) -> object:  # at the atan2's character, as a fold would be
        raise ExpressionError("this constant part overflows or is undefined", args[-1])

    monkeypatch.setattr(module, "_atan2", overflowing)
    with pytest.raises(SceneError) as error:
        load_scene_text(text, "s.yaml")
    assert "s.yaml:1:41: objects[0].y: its derivative: this constant part overflows" in str(
        error.value)
    # without derived normals nothing is differentiated, and the surface loads
    load_scene_text(text.replace("z: v}", "z: v, normals: none}"), "s.yaml")
