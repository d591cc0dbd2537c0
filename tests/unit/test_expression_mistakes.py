"""A student's formula mistakes, said in their words at their character: a product written
without its * and ^ for a power, where Python's parser would say "invalid decimal literal",
"Perhaps you forgot a comma?" or "the operator BitXor"."""

from __future__ import annotations

import pytest

import eggscene.expression as ex
from eggscene.config.loader import load_scene_bytes
from eggscene.errors import SceneError

MISTAKES = [
    ("2*sin(pi*u)*cos(2*pi*v)^2", 23, "use ** for powers", "write 2*sin(pi*u)*cos(2*pi*v)**2"),
    ("u^2 + v", 1, "use ** for powers", "write u**2"),
    ("2*cos(pi u)", 9, "a * is missing between pi and u", "write pi*u"),
    ("2u", 1, "a * is missing between 2 and u", "write 2*u"),
    ("3 + 2pi*v", 5, "a * is missing between 2 and pi", "write 2*pi"),
    ("2(u + 1)", 1, "a * is missing between 2 and (u + 1)", "write 2*(u + 1)"),
    ("(u+1)(v+1)", 5, "a * is missing between (u+1) and (v+1)", "write (u+1)*(v+1)"),
    ("sin(u) cos(v)", 7, "a * is missing between sin(u) and cos(v)", "write sin(u)*cos(v)"),
    ("0.5 sin(u)", 4, "a * is missing between 0.5 and sin(u)", "write 0.5*sin(u)"),
    ("sin u", 4, "sin needs brackets around its argument", "write sin(u)"),
    ("u % 2", 2, "the operator % is not allowed", "+ - * / **"),
]


@pytest.mark.parametrize(("source", "offset", "message", "hint"), MISTAKES)
def test_each_mistake_is_said_at_its_character(source, offset, message, hint):
    with pytest.raises(ex.ExpressionError) as caught:
        ex.parse(source)
    assert message in caught.value.message and hint in caught.value.hint
    assert caught.value.offset == offset


@pytest.mark.parametrize("source", ["2*u", "2 * pi * v", "1e5*u", "2.5e-3 + u", "sin(u)*cos(v)",
                                    "-(u + 1)*(v + 1)", "u**2", "pow(u, 2)", ".5*u"])  # fmt: skip
def test_well_written_formulas_are_not_taken_for_mistakes(source):
    ex.parse(source)


def test_in_a_scene_the_place_is_the_line_and_column_of_the_character():
    text = (b'objects:\n  - shape: parametric\n    x: "cos(2*pi*v)^2"\n    y: "2u"\n'
            b'    z: "v"\nlights:\n  - position: [0, 0, 10]\n')  # fmt: skip
    with pytest.raises(SceneError) as caught:
        load_scene_bytes(text, "s.yaml")
    lines = str(caught.value).splitlines()
    assert any(line.startswith("s.yaml:3:20: objects[0].x: use ** for powers") for line in lines)
    assert any(line.startswith("s.yaml:4:10: objects[0].y: a * is missing between 2 and u")
               and "write 2*u" in line for line in lines)  # fmt: skip
